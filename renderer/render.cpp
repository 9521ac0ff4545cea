// [SECTION] ISA names and detection
// [SECTION] Scene set-up
// [SECTION] Ray set-up and empty-space spans
// [SECTION] Scalar reference kernel
// [SECTION] Ground-truth `reference` kernel
// [SECTION] Frame driver
#include "render.h"

#include <chrono>
#include <functional>
#include <cmath>
#include <limits>

#include "error.h"
#include "kernel.h"
#include "kernel_shading.h"

namespace tauview {

// [SECTION] ISA names and detection

// isa_name and parse_isa: isa.cpp (the session code and its fuzz target need only the names).

bool cpu_supports(Isa isa) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  switch (isa) {
    case Isa::scalar: return true;
    case Isa::sse4: return __builtin_cpu_supports("sse4.1") && __builtin_cpu_supports("sse4.2");
    case Isa::avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case Isa::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
    case Isa::automatic: return true;
  }
  return false;
#else
  return isa == Isa::scalar || isa == Isa::automatic;
#endif
}

bool isa_available(Isa i) {
  if (i == Isa::scalar || i == Isa::automatic) return true;
  return cpu_supports(i) && simd_kernel(i) != nullptr;
}

Isa best_isa() {
  for (Isa i : {Isa::avx512, Isa::avx2, Isa::sse4})
    if (isa_available(i)) return i;
  return Isa::scalar;
}

// [SECTION] Scene set-up

BakeParams bake_params(Method method, double step, std::optional<double> threshold, DataWindow window,
                       int table_size, bool shade) {
  BakeParams p;
  p.size = table_size;
  p.step = step;
  p.threshold = threshold;
  p.window = window;
  p.full_table = method == Method::preint_full;
  p.moments = shade;
  p.full_back_table = shade && method == Method::preint_full;  // its lit 2D companion
  return p;
}

Scene bake_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf, const BakeParams& p,
                 std::shared_ptr<const EmptySpaceMap> ess, SceneBuildTimes* times) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto tables = std::make_shared<BakedTables>(bake_for(tf, p, volume->volume()));
  const auto t1 = clock::now();
  const bool classify = !ess;
  if (classify) ess = std::make_shared<EmptySpaceMap>(classify_macrocells(*volume, *tables));
  const auto t2 = clock::now();
  if (times) {
    times->bake_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    times->ess_us = classify ? std::chrono::duration<double, std::micro>(t2 - t1).count() : 0;
  }
  Scene s;
  s.ess = std::move(ess);
  s.tables = std::move(tables);
  s.volume = std::move(volume);
  s.tf = tf;
  s.threshold = p.threshold;
  s.bake = p;
  return s;
}

Scene make_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf, Method method,
                 double step, std::optional<double> threshold, std::optional<DataWindow> window,
                 int table_size, bool shade) {
  const DataWindow w = window ? *window : default_window(volume->volume());
  return bake_scene(std::move(volume), tf, bake_params(method, step, threshold, w, table_size, shade));
}

// [SECTION] Ray set-up and empty-space spans

namespace {

// Slab test against the box [0, n-1] in voxel coordinates.
bool intersect_box(const double o[3], const double d[3], const int n[3], double& t_in, double& t_out) {
  t_in = 0, t_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    double hi = n[a] - 1;
    if (std::abs(d[a]) < 1e-300) {
      if (o[a] < 0 || o[a] > hi) return false;
      continue;
    }
    double inv = 1.0 / d[a];
    double t1 = (0 - o[a]) * inv, t2 = (hi - o[a]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  return t_out > t_in;
}

// Appends the samples covering the world-t interval [ta, tb] as a span, merging with the last.
void add_span(RaySetup& r, double t_enter, double step, double ta, double tb) {
  int k0 = std::max(0, int(std::floor((ta - t_enter) / step)) - 1);
  int k1 = std::min(r.k_full, int(std::ceil((tb - t_enter) / step)) + 1);
  if (k1 <= k0) {
    if (k0 >= r.k_full && r.tail > 0) k0 = r.k_full, k1 = r.k_full;  // only the tail
    else return;
  }
  if (r.spans > 0 && k0 <= r.k1[r.spans - 1]) {
    r.k1[r.spans - 1] = std::max(r.k1[r.spans - 1], k1);
    return;
  }
  if (r.spans == kMaxSpans) {  // out of slots: cover the gap instead
    r.k1[r.spans - 1] = k1;
    return;
  }
  r.k0[r.spans] = k0, r.k1[r.spans] = k1;
  ++r.spans;
}

// Walks the macrocells the ray crosses (Amanatides & Woo) and records spans over the non-empty
// ones.
void ess_spans(const KernelContext& c, const double o[3], const double d[3], double t_in, double t_out,
               RaySetup& r) {
  const EmptySpaceMap& m = *c.ess;
  const int g[3] = {m.gx, m.gy, m.gz};
  const double b = m.cell;
  int cell[3], stepi[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    double p = o[a] + d[a] * t_in;
    cell[a] = std::clamp(int(std::floor(p / b)), 0, g[a] - 1);
    if (d[a] > 0) {
      stepi[a] = 1;
      t_max[a] = t_in + ((cell[a] + 1) * b - p) / d[a];
      t_delta[a] = b / d[a];
    } else if (d[a] < 0) {
      stepi[a] = -1;
      t_max[a] = t_in + (cell[a] * b - p) / d[a];
      t_delta[a] = -b / d[a];
    } else {
      stepi[a] = 0;
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  double t = t_in;
  bool open = false;
  double open_t = 0;
  while (t < t_out) {
    int a = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    double t_next = std::min(t_max[a], t_out);
    bool empty = m.is_empty(cell[0], cell[1], cell[2]);
    if (!empty && !open) open = true, open_t = t;
    if (empty && open) {
      add_span(r, t_in, c.step, open_t, t);
      open = false;
    }
    t = t_next;
    cell[a] += stepi[a];
    t_max[a] += t_delta[a];
    if (cell[a] < 0 || cell[a] >= g[a]) break;
  }
  if (open) add_span(r, t_in, c.step, open_t, t_out);
}

}  // namespace

void make_ray_frame(KernelContext& c) {
  const Camera& cam = c.camera;
  const double W = c.opts.width, H = c.opts.height, aspect = cam.aspect_for(c.opts.width, c.opts.height);
  const double he = cam.half_extent;
  // Camera::ray: sx = (((px + 0.5) / W * 2 - 1) * aspect + center_x) * he,
  // sy = (1 - (py + 0.5) / H * 2 + center_y) * he.
  const double sx0 = ((1.0 / W - 1.0) * aspect + cam.center_x) * he, sx1 = 2.0 * aspect * he / W;
  const double sy0 = (1.0 - 1.0 / H + cam.center_y) * he, sy1 = -2.0 * he / H;
  RayFrame& f = c.rays;
  f.ortho = cam.ortho;
  f.piece = c.opts.piece.has_value();
  const int n[3] = {c.nx, c.ny, c.nz};
  for (int a = 0; a < 3; ++a) {
    const double sp = c.spacing[a];
    f.inv_spacing[a] = float(1.0 / sp);
    f.hi[a] = float(n[a] - 1);
    if (f.piece) {
      const RenderOptions::Piece& p = *c.opts.piece;
      auto vox = [&](double w) { return float((w - c.box_min[a]) / sp); };  // infinities stay
      f.whole_lo[a] = vox(p.whole_lo[a]), f.whole_hi[a] = vox(p.whole_hi[a]);
      f.own_lo[a] = vox(p.own_lo[a]), f.own_hi[a] = vox(p.own_hi[a]);
    }
    if (cam.ortho) {
      f.a[a] = float((cam.position[a] + cam.right[a] * sx0 + cam.up[a] * sy0 - c.box_min[a]) / sp);
      f.b[a] = float(cam.right[a] * sx1 / sp);
      f.c[a] = float(cam.up[a] * sy1 / sp);
      f.dir[a] = float(cam.forward[a] / sp);
    } else {
      f.a[a] = float(cam.forward[a] + cam.right[a] * sx0 + cam.up[a] * sy0);
      f.b[a] = float(cam.right[a] * sx1);
      f.c[a] = float(cam.up[a] * sy1);
      f.o[a] = float((cam.position[a] - c.box_min[a]) / sp);
    }
  }
}

bool piece_range(const RayFrame& f, const float o[3], const float d[3], float step, RaySetup& r) {
  // The same float operations as the SIMD packets' piece_range_v (kernel_impl-inl.h).
  auto slab = [&](const float* lo, const float* hi, float& tin, float& tout) {
    tin = 0, tout = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-30f) {
        if (o[a] < lo[a] || o[a] > hi[a]) return false;
        continue;
      }
      const float inv = 1.0f / d[a];
      float t1 = (lo[a] - o[a]) * inv, t2 = (hi[a] - o[a]) * inv;
      if (t2 < t1) std::swap(t1, t2);
      if (tin < t1) tin = t1;
      if (t2 < tout) tout = t2;
    }
    return tout > tin;
  };
  float g_in, g_out, o_in, o_out;
  if (!slab(f.whole_lo, f.whole_hi, g_in, g_out) || !slab(f.own_lo, f.own_hi, o_in, o_out)) return false;
  // The whole ray: samples g_in + k step, k = 0 .. K, then a partial segment to g_out. Segment k
  // ends at sample k; this piece takes k in [k_lo, k_hi], those ending in [o_in, o_out).
  const float steps = (g_out - g_in) / step;
  const float kf = std::floor(steps);
  float tail = steps - kf;
  if (tail < 1e-4f) tail = 0;
  const float k_lo = std::max(1.0f, std::ceil((o_in - g_in) / step));
  const float k_hi = std::min(kf, std::ceil((o_out - g_in) / step) - 1.0f);
  const bool owns_tail = tail > 0 && o_in <= g_out && g_out < o_out;
  const int n = std::max(0, int(k_hi - k_lo) + 1);
  if (n == 0 && !owns_tail) return false;
  r.t0 = g_in + (k_lo - 1.0f) * step;
  r.k_full = n;
  r.tail = owns_tail ? tail : 0.0f;
  r.t_tail = g_out;
  r.nominal = float(n) + r.tail;
  return true;
}

void setup_ray(const KernelContext& c, int px, int py, RaySetup& r) {
  r.hit = false;
  r.spans = 0;
  const RayFrame& f = c.rays;
  const float fx = float(px), fy = float(py);
  float o[3], d[3];
  if (f.ortho) {
    for (int a = 0; a < 3; ++a) o[a] = (f.a[a] + fx * f.b[a]) + fy * f.c[a], d[a] = f.dir[a];
  } else {
    float v[3];
    for (int a = 0; a < 3; ++a) v[a] = (f.a[a] + fx * f.b[a]) + fy * f.c[a];
    const float inv_len = 1.0f / std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; ++a) o[a] = f.o[a], d[a] = v[a] * inv_len * f.inv_spacing[a];
  }
  // Slab test against [0, n - 1]; the operations of the SIMD packets' set-up, in their order.
  float t_in = 0, t_out = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-30f) {
      if (o[a] < 0 || o[a] > f.hi[a]) return;
      continue;
    }
    const float inv = 1.0f / d[a];
    float t1 = (0.0f - o[a]) * inv, t2 = (f.hi[a] - o[a]) * inv;
    if (t2 < t1) std::swap(t1, t2);
    if (t_in < t1) t_in = t1;
    if (t2 < t_out) t_out = t2;
  }
  if (!(t_out > t_in)) return;
  r.ox = o[0], r.oy = o[1], r.oz = o[2];
  r.dx = d[0], r.dy = d[1], r.dz = d[2];
  if (f.piece) {
    if (!piece_range(f, o, d, c.step, r)) return;
    t_in = r.t0, t_out = r.tail > 0 ? r.t_tail : r.t0 + float(r.k_full) * c.step;
  } else {
    r.t0 = t_in;
    const float steps = (t_out - t_in) / c.step;
    r.nominal = steps;
    const float k_full = std::floor(steps);
    r.k_full = int(k_full);
    r.tail = steps - k_full;
    if (r.tail < 1e-4f) r.tail = 0;
    r.t_tail = t_out;
  }
  r.hit = true;
  if (!c.ess) {
    r.spans = 1;
    r.k0[0] = 0, r.k1[0] = r.k_full;
    return;
  }
  const double ov[3] = {o[0], o[1], o[2]}, dv[3] = {d[0], d[1], d[2]};
  ess_spans(c, ov, dv, t_in, t_out, r);
}

// [SECTION] Scalar reference kernel

uint64_t trace_ray_scalar(const KernelContext& c, const RaySetup& r, RayState& st) {
  uint64_t samples = 0;
  const Method m = c.opts.method;
  float s_prev = 0;
  bool reached_end = false;
  for (int sp = 0; sp < r.spans; ++sp) {
    // Entering non-empty space: the previous sample is taken afresh (the pre-integration rule
    // needs both ends of the first segment).
    s_prev = sample_k(c, r, r.k0[sp]);
    ++samples;
    for (int k = r.k0[sp] + 1; k <= r.k1[sp]; ++k) {
      float s = sample_k(c, r, k);
      ++samples;
      Rgba seg;
      if (classify_segment(c, m, s_prev, s, 1.0f, seg)) st.add(seg);
      s_prev = s;
      if (st.trans < c.ert) return samples;
    }
    reached_end = r.k1[sp] == r.k_full;
  }
  if (reached_end) trace_tail(c, r, s_prev, st, samples);
  return samples;
}

void tile_scalar(const KernelContext& c, const Tile& tile, float* out, TileStats& stats) {
  RaySetup r;
  for (int py = tile.y0; py < tile.y1; ++py)
    for (int px = tile.x0; px < tile.x1; ++px) {
      setup_ray(c, c.lat_x + c.lat_s * px, c.lat_y + c.lat_s * py, r);
      RayState st;
      if (r.hit) {
        stats.nominal += r.nominal;
        stats.samples += c.shade ? trace_ray_scalar_shaded(c, r, st) : trace_ray_scalar(c, r, st);
      }
      store_pixel(out, c.out_w, px, py, st);
    }
}

// [SECTION] Ground-truth `reference` kernel
//
// Double precision, the continuous transfer function (no table), sub-steps of at most
// opts.reference_step grid units with the exact exp and self-attenuation inside each sub-step
// (midpoint rule, second order). No early termination beyond a translucency of 1e-9.

namespace {

double sample_reference(const KernelContext& c, double x, double y, double z) {
  const Volume& v = c.volume->volume();
  double p[3] = {x, y, z};
  int i[3];
  double f[3];
  const int n[3] = {c.nx, c.ny, c.nz};
  for (int a = 0; a < 3; ++a) {
    double q = std::clamp(p[a], 0.0, double(n[a] - 1));
    i[a] = std::min(int(q), n[a] - 2);
    f[a] = q - i[a];
  }
  double corner[8];
  for (int k = 0; k < 8; ++k) corner[k] = v.value(v.index(i[0] + (k & 1), i[1] + ((k >> 1) & 1), i[2] + (k >> 2)));
  auto l = [](double a, double b, double t) { return a + t * (b - a); };
  double c0 = l(l(corner[0], corner[1], f[0]), l(corner[2], corner[3], f[0]), f[1]);
  double c1 = l(l(corner[4], corner[5], f[0]), l(corner[6], corner[7], f[0]), f[1]);
  return l(c0, c1, f[2]);
}

}  // namespace

void tile_reference(const KernelContext& c, const Tile& tile, float* out, TileStats& stats) {
  const Scene& scene = *c.scene;
  const TransferFunction& tf = scene.tf;
  const double min_spacing = std::min({c.spacing[0], c.spacing[1], c.spacing[2]});
  const double h_max = c.opts.reference_step * min_spacing;
  const int n[3] = {c.nx, c.ny, c.nz};
  for (int py = tile.y0; py < tile.y1; ++py)
    for (int px = tile.x0; px < tile.x1; ++px) {
      if (c.shade) {
        double col[3], trans;
        reference_ray_shaded(c, c.lat_x + c.lat_s * px, c.lat_y + c.lat_s * py, col, trans, stats);
        float* p = out + (size_t(py) * c.out_w + px) * 4;
        p[0] = float(col[0]), p[1] = float(col[1]), p[2] = float(col[2]), p[3] = float(1 - trans);
        continue;
      }
      Vec3 o, d;
      c.camera.ray(c.lat_x + c.lat_s * px, c.lat_y + c.lat_s * py, c.opts.width, c.opts.height, o, d);
      double ov[3], dv[3];
      for (int a = 0; a < 3; ++a) ov[a] = (o[a] - c.box_min[a]) / c.spacing[a], dv[a] = d[a] / c.spacing[a];
      double t_in, t_out;
      double col[3] = {0, 0, 0}, trans = 1;
      // With a piece, the integral over its own box only.
      const bool hit = intersect_box(ov, dv, n, t_in, t_out) && clip_to_piece(c, ov, dv, t_in, t_out);
      if (hit) {
        double len = t_out - t_in;
        stats.nominal += len / c.step;
        long steps = std::max(1L, long(std::ceil(len / h_max)));
        double h = len / double(steps);
        for (long i = 0; i < steps && trans > 1e-9; ++i) {
          double t = t_in + (double(i) + 0.5) * h;
          double s = sample_reference(c, ov[0] + t * dv[0], ov[1] + t * dv[1], ov[2] + t * dv[2]);
          ++stats.samples;
          if (scene.threshold && s < *scene.threshold) continue;
          double tau = tf.tau(s);
          if (tau <= 0) continue;
          double alpha = -std::expm1(-tau * h);
          auto rgb = tf.rgb(s);
          for (int k = 0; k < 3; ++k) col[k] += trans * rgb[size_t(k)] * alpha;
          trans *= 1 - alpha;
        }
      }
      float* p = out + (size_t(py) * c.out_w + px) * 4;
      p[0] = float(col[0]), p[1] = float(col[1]), p[2] = float(col[2]), p[3] = float(1 - trans);
    }
}

// [SECTION] Frame driver

namespace {
constexpr int kTileSize = 16;
constexpr size_t kCoverageCells = 8192;
static_assert(kTileSize % kCoverageBlock == 0, "coverage blocks tile the tiles");
}  // namespace

// The ESS screen coverage of kernel.h. Each non-empty macrocell's box (in world space, the full
// cell even where it overhangs the volume) is projected through the camera's own pixel mapping
// (Camera::ray inverted: the corner P = pos + l * (fw + sx * rt + sy * up), or pos + sx * rt +
// sy * up + l * fw for ortho), and the blocks of its pixel rectangle, padded by a pixel, get the
// cell's range of t: perspective, from the camera's distance to the box to its farthest corner
// (t is the world distance along a unit ray from the camera); ortho, l over the corners. The
// ranges are widened by a relative 1e-5 against rounding. The corners are the lattice points of
// the grid, projected once each (a point is a corner of up to 8 cells).
//
// The grid is the finest level of the map with at most kCoverageCells non-empty cells and
// kCoverageCells * 8 lattice points (coarser levels bound the rays less tightly but cost less).
// No coverage (walk every ray) when the camera basis is degenerate or a corner of the grid's box
// is not in front of a perspective camera (the lattice lies inside that box: l is linear).
bool ess_coverage_plan(const KernelContext& c, Coverage& cov, int parts) {
  const EmptySpaceMap& m = *c.ess;
  cov.cell = m.cell, cov.gx = m.gx, cov.gy = m.gy, cov.gz = m.gz;
  cov.empty = m.empty.data();
  size_t nonempty = size_t(m.gx) * size_t(m.gy) * size_t(m.gz) - m.empty_count;
  auto points = [&] { return size_t(cov.gx + 1) * size_t(cov.gy + 1) * size_t(cov.gz + 1); };
  for (size_t l = 0; nonempty > kCoverageCells || points() > 8 * kCoverageCells; ++l) {
    if (l == m.coarse.size()) return false;
    const EmptySpaceMap::Level& lv = m.coarse[l];
    cov.cell = lv.cell, cov.gx = lv.gx, cov.gy = lv.gy, cov.gz = lv.gz, cov.empty = lv.empty.data();
    nonempty = lv.nonempty;
  }
  const Camera& cam = c.camera;
  const int W = c.opts.width, H = c.opts.height;
  // Rows of M^-1 for M = [fw rt up] (columns): (l, sx', sy') = M^-1 v for v = P - pos; pixel
  // x = sx / (he aspect) * W/2 + W/2 - 1/2 with sx = sx' / l (perspective) or sx' (ortho), pixel
  // y likewise. The scales are folded into the rows, so a point costs one division.
  const Vec3 f = cam.forward, r = cam.right, u = cam.up;
  const Vec3 c0 = cross(r, u), c1 = cross(u, f), c2 = cross(f, r);
  const double det = dot(f, c0);
  if (!(std::abs(det) > 1e-9) || !(cam.half_extent > 0)) return false;
  const double aspect = cam.aspect_for(W, H), he = cam.half_extent;
  cov.r_l = c0 * (1.0 / det);
  cov.r_x = c1 * (0.5 * W / (he * aspect * det));
  cov.r_y = c2 * (-0.5 * H / (he * det));
  // An off-axis camera's image centre sits at (center_x, center_y) half extents from the axis.
  cov.x0 = 0.5 * W - 0.5 - cam.center_x * 0.5 * W / aspect, cov.y0 = 0.5 * H - 0.5 + cam.center_y * 0.5 * H;
  if (!cam.ortho)
    for (int k = 0; k < 8; ++k) {
      const int g[3] = {k & 1 ? cov.gx : 0, k & 2 ? cov.gy : 0, k & 4 ? cov.gz : 0};
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = c.box_min[a] + g[a] * double(cov.cell) * c.spacing[a];
      if (!(dot(p - cam.position, cov.r_l) > 1e-9)) return false;
    }
  const int cw = (W - c.lat_x + c.lat_s - 1) / c.lat_s, ch = (H - c.lat_y + c.lat_s - 1) / c.lat_s;
  cov.bw = (cw + kCoverageBlock - 1) / kCoverageBlock, cov.bh = (ch + kCoverageBlock - 1) / kCoverageBlock;
  cov.parts = std::max(1, parts);
  cov.ranges.resize(size_t(cov.parts) * size_t(cov.bw) * size_t(cov.bh) * 2);
  if (cov.lattice.size() < size_t(cov.parts)) cov.lattice.resize(size_t(cov.parts));
  return true;
}

// Part p of the coverage: the cells of z slabs [gz p / parts, gz (p + 1) / parts), from its own
// lattice points, into its own copy of the block ranges.
void ess_coverage_part(const KernelContext& c, Coverage& cov, int part) {
  const Camera& cam = c.camera;
  const int W = c.opts.width, H = c.opts.height, bw = cov.bw, bh = cov.bh;
  float* ranges = cov.ranges.data() + size_t(part) * size_t(bw) * size_t(bh) * 2;
  for (size_t i = 0; i < size_t(bw) * size_t(bh) * 2; i += 2)
    ranges[i] = std::numeric_limits<float>::infinity(), ranges[i + 1] = -std::numeric_limits<float>::infinity();
  const int gx = cov.gx, gy = cov.gy;
  const int z0 = int(int64_t(cov.gz) * part / cov.parts), z1 = int(int64_t(cov.gz) * (part + 1) / cov.parts);
  if (z1 <= z0) return;
  const double b = cov.cell;
  // Lattice point (i, j, k) for k in [z0, z1]: pixel x, pixel y, t (perspective: t squared).
  const int lx = gx + 1, ly = gy + 1;
  std::vector<double>& lattice = cov.lattice[size_t(part)];
  lattice.resize(size_t(z1 - z0 + 1) * size_t(ly) * size_t(lx) * 3);
  double* lat = lattice.data();
  // Along a lattice row only x moves: v, l, ax and ay step by constants.
  const double dx = b * c.spacing[0];
  const Vec3 step_v{dx, 0, 0};
  const double dl = dot(step_v, cov.r_l), dax = dot(step_v, cov.r_x), day = dot(step_v, cov.r_y);
  for (int k = z0; k <= z1; ++k)
    for (int j = 0; j < ly; ++j) {
      const Vec3 v0 = Vec3{c.box_min[0], c.box_min[1] + j * b * c.spacing[1], c.box_min[2] + k * b * c.spacing[2]} -
                      cam.position;
      const double l0 = dot(v0, cov.r_l), ax0 = dot(v0, cov.r_x), ay0 = dot(v0, cov.r_y);
      const double yz2 = v0.y * v0.y + v0.z * v0.z;
      for (int i = 0; i < lx; ++i, lat += 3) {
        const double l = l0 + i * dl, ax = ax0 + i * dax, ay = ay0 + i * day, vx = v0.x + i * dx;
        if (cam.ortho) {
          lat[0] = ax + cov.x0, lat[1] = ay + cov.y0, lat[2] = l;
        } else {  // l > 0: ess_coverage_plan() checked the grid's box
          const double inv_l = 1.0 / l;
          // The squared distance: a cell's range needs the square root of its largest only.
          lat[0] = ax * inv_l + cov.x0, lat[1] = ay * inv_l + cov.y0, lat[2] = vx * vx + yz2;
        }
      }
    }
  const size_t sy_l = size_t(lx) * 3, sz_l = size_t(lx) * size_t(ly) * 3;
  for (int z = z0; z < z1; ++z)
    for (int y = 0; y < gy; ++y)
      for (int x = 0; x < gx; ++x) {
        if (cov.empty[(size_t(z) * gy + size_t(y)) * gx + size_t(x)]) continue;
        double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300, t_lo = 1e300, t_hi = -1e300;
        const double* p0 = lattice.data() + size_t(z - z0) * sz_l + size_t(y) * sy_l + size_t(x) * 3;
        for (int k = 0; k < 8; ++k) {
          const double* p = p0 + (k & 1 ? 3 : 0) + (k & 2 ? sy_l : 0) + (k & 4 ? sz_l : 0);
          lo_x = std::min(lo_x, p[0]), hi_x = std::max(hi_x, p[0]);
          lo_y = std::min(lo_y, p[1]), hi_y = std::max(hi_y, p[1]);
          t_lo = std::min(t_lo, p[2]), t_hi = std::max(t_hi, p[2]);
        }
        if (!(hi_x >= -1.0 && lo_x <= W && hi_y >= -1.0 && lo_y <= H)) continue;
        if (!cam.ortho) {  // the nearest point of the box need not be a corner
          t_hi = std::sqrt(t_hi);
          const int g0[3] = {x, y, z};
          Vec3 q;
          for (int a = 0; a < 3; ++a) {
            const double lo = c.box_min[a] + g0[a] * b * c.spacing[a], hi = c.box_min[a] + (g0[a] + 1) * b * c.spacing[a];
            q[a] = std::clamp(cam.position[a], lo, hi);
          }
          t_lo = length(q - cam.position);
        }
        const float tl = float(t_lo - 1e-5 * std::abs(t_lo) - 1e-6), th = float(t_hi + 1e-5 * std::abs(t_hi) + 1e-6);
        // The blocks of compact pixels whose camera pixels the padded rectangle reaches (with
        // the lattice, compact x = (camera x - lat_x) / lat_s; floor() keeps it conservative).
        const double ls = c.lat_s, lat_x = c.lat_x, lat_y = c.lat_y;
        const int bx0 = std::max(0, int(std::floor((lo_x - 1.0 - lat_x) / ls / kCoverageBlock)));
        const int bx1 = std::min(bw - 1, int(std::floor((hi_x + 1.0 - lat_x) / ls / kCoverageBlock)));
        const int by0 = std::max(0, int(std::floor((lo_y - 1.0 - lat_y) / ls / kCoverageBlock)));
        const int by1 = std::min(bh - 1, int(std::floor((hi_y + 1.0 - lat_y) / ls / kCoverageBlock)));
        for (int by = by0; by <= by1; ++by)
          for (int bx = bx0; bx <= bx1; ++bx) {
            float* e = &ranges[(size_t(by) * bw + bx) * 2];
            e[0] = std::min(e[0], tl), e[1] = std::max(e[1], th);
          }
      }
}

bool ess_coverage(const KernelContext& c, Coverage& cov) {
  if (!ess_coverage_plan(c, cov, 1)) return false;
  ess_coverage_part(c, cov, 0);
  return true;
}

namespace {
constexpr int kMaxImageSide = 16384;
}

Renderer::Renderer(int threads) : pool_(threads > 0 ? threads - 1 : -1), coverage_(std::make_unique<Coverage>()) {}
Renderer::~Renderer() = default;

RenderStats Renderer::render(const Scene& scene, const Camera& camera, const RenderOptions& opts, Frame& out,
                             const CancelToken* cancel) {
  if (opts.width <= 0 || opts.height <= 0 || opts.width > kMaxImageSide || opts.height > kMaxImageSide)
    throw Error("image size must be between 1 and " + std::to_string(kMaxImageSide) + " pixels per side");
  TAUVIEW_CHECK(scene.volume && scene.tables);
  if (opts.method == Method::preint_full && scene.tables->full.empty())
    throw Error("preint-full needs a scene baked with its 2D table");
  if (!(opts.ert >= 0 && opts.ert < 1)) throw Error("early ray termination threshold must be in [0, 1)");
  if (opts.lattice_stride < 1 || opts.lattice_x < 0 || opts.lattice_y < 0 || opts.lattice_x >= opts.lattice_stride ||
      opts.lattice_y >= opts.lattice_stride || opts.lattice_x >= opts.width || opts.lattice_y >= opts.height)
    throw Error("pixel lattice offsets must lie in [0, stride) and inside the image");
  if (opts.lattice_row0 < 0 || opts.lattice_rows < 0 || opts.lattice_height() <= 0)
    throw Error("pixel lattice band must start inside the image and have rows >= 0");
  const int out_w = opts.lattice_width(), out_h = opts.lattice_height();

  const PreparedVolume& pv = *scene.volume;
  const Volume& v = pv.volume();
  KernelContext c;
  c.scene = &scene;
  c.volume = &pv;
  c.tables = scene.tables.get();
  c.ess = opts.ess ? scene.ess.get() : nullptr;
  c.camera = camera;
  c.opts = opts;
  c.nx = v.dims[0], c.ny = v.dims[1], c.nz = v.dims[2];
  if (opts.layout == Layout::redundant) {
    if (v.is16) c.red16 = pv.redundant16();
    else c.red8 = pv.redundant8();
  } else {
    if (v.is16) c.data16 = v.data16.data();
    else c.data8 = v.data8.data();
  }
  Vec3 ext = v.extent();
  for (int a = 0; a < 3; ++a) {
    c.spacing[a] = v.spacing[a];
    c.box_min[a] = -0.5 * ext[a];
  }
  c.step = c.tables->step;
  make_ray_frame(c);
  c.out_w = out_w;
  // A band's compact row 0 is the lattice's row lattice_row0.
  c.lat_s = opts.lattice_stride, c.lat_x = opts.lattice_x, c.lat_y = opts.lattice_y + opts.lattice_stride * opts.lattice_row0;
  c.ert = opts.ert;
  c.threshold = opts.threshold_skip ? c.tables->threshold_coord : -1.0f;
  c.table_top = float(c.tables->size - 1);
  c.coord_scale = c.tables->coord_scale;
  c.coord_offset = c.tables->coord_offset;
  setup_shading(c);

  RenderStats stats;
  TileKernel kernel = tile_scalar;
  stats.isa = Isa::scalar;
  if (opts.method == Method::reference) {
    kernel = tile_reference;
  } else if (opts.isa != Isa::scalar) {
    Isa isa = opts.isa == Isa::automatic ? best_isa() : opts.isa;
    if (!cpu_supports(isa)) throw Error(std::string("this CPU does not support ") + isa_name(isa));
    if (isa != Isa::scalar) {
      TileKernel k = simd_kernel(isa);
      if (!k) throw Error(std::string("this build has no ") + isa_name(isa) + " kernel");
      kernel = k;
      stats.isa = isa;
    }
  }

  if (out.width != out_w || out.height != out_h) out.resize(out_w, out_h);
  const int tiles_x = (out_w + kTileSize - 1) / kTileSize;
  const int tiles_y = (out_h + kTileSize - 1) / kTileSize;
  const int threads = opts.threads > 0 ? std::min(opts.threads, pool_.max_threads()) : pool_.max_threads();
  // The ESS coverage is the frame's first phase, one part per thread.
  int coverage_parts = 0;
  if (c.ess && kernel != tile_scalar && kernel != tile_reference && ess_coverage_plan(c, *coverage_, threads)) {
    coverage_parts = coverage_->parts;
    c.coverage = coverage_->ranges.data();
    c.coverage_w = coverage_->bw;
    c.coverage_parts = coverage_->parts;
    c.coverage_stride = size_t(coverage_->bw) * size_t(coverage_->bh) * 2;
    c.coverage_walk = coverage_->cell != c.ess->cell;
  }
  const auto coverage_job = [&](int part, int) { ess_coverage_part(c, *coverage_, part); };
  const ThreadPool::Fn coverage_part = std::ref(coverage_job);
  slots_.assign(size_t(threads), Slot{});
  std::vector<Slot>& slots = slots_;
  float* pixels = out.rgba.data();
  auto t_start = std::chrono::steady_clock::now();
  const auto tile_job = [&](int index, int slot) {
    Slot& sl = slots[size_t(slot)];
    if (sl.cancelled || (cancel && cancel->cancelled())) {
      sl.cancelled = true;
      return;
    }
    Tile t;
    t.x0 = (index % tiles_x) * kTileSize, t.y0 = (index / tiles_x) * kTileSize;
    t.x1 = std::min(t.x0 + kTileSize, out_w), t.y1 = std::min(t.y0 + kTileSize, out_h);
    TileStats ts;
    kernel(c, t, pixels, ts);
    sl.samples += ts.samples, sl.nominal += ts.nominal;
  };
  // std::ref: a std::function holding a reference never allocates (the closure itself would
  // not fit its small buffer: one allocation per frame).
  pool_.run(tiles_x * tiles_y, threads, std::ref(tile_job), coverage_parts, &coverage_part);
  stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  for (auto& sl : slots) {
    stats.samples += sl.samples;
    if (opts.nominal) stats.nominal_samples += sl.nominal;
    stats.cancelled = stats.cancelled || sl.cancelled;
  }
  return stats;
}

RenderStats render_frame(const Scene& scene, const Camera& camera, const RenderOptions& opts, Frame& out) {
  Renderer r(opts.threads);
  return r.render(scene, camera, opts, out);
}

}  // namespace tauview
