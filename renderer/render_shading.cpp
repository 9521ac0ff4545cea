// Shading's parts of the scalar kernels (kernel_shading.h): the lit ray loop, the lit
// `reference` ray and the frame's shading set-up.
#include <cmath>
#include <limits>

#include "error.h"
#include "kernel_shading.h"

namespace tauview {

void setup_shading(KernelContext& c) {
  const Shading& sh = c.opts.shading;
  c.shade = sh.on;
  if (!sh.on) return;
  validate(sh);
  const Method m = c.opts.method;
  if (m != Method::standard && m != Method::reference && c.tables->moment.empty())
    throw Error(std::string("shaded ") + method_name(m) + " needs a scene baked with its moment table (shade)");
  c.light = make_light_setup(sh, c.camera);
  const PreparedVolume& pv = *c.volume;
  const Volume& v = pv.volume();
  for (int a = 0; a < 3; ++a) c.grad_scale[a] = float(1.0 / v.spacing[a]);
  c.value_scale = float(std::abs(v.value_scale));
  if (m != Method::reference && pv.shaded_bytes() <= c.opts.gradient_budget) {
    if (v.is16) c.shaded16 = pv.shaded16();
    else c.shaded8 = pv.shaded8();
    if (c.light.go) {
      c.gmag16 = pv.gradient_magnitude16();
      c.gmag_scale = float(pv.gradient_magnitude_max() / 65535.0);
    }
  }
}

uint64_t trace_ray_scalar_shaded(const KernelContext& c, const RaySetup& r, RayState& st) {
  uint64_t samples = 0;
  const Method m = c.opts.method;
  LitSample prev, cur;
  bool reached_end = false;
  for (int sp = 0; sp < r.spans; ++sp) {
    lit_sample_k(c, r, r.k0[sp], prev);
    ++samples;
    for (int k = r.k0[sp] + 1; k <= r.k1[sp]; ++k) {
      lit_sample_k(c, r, k, cur);
      ++samples;
      Rgba seg;
      if (classify_segment_shaded(c, m, prev, cur, 1.0f, seg)) st.add(seg);
      prev = cur;
      if (st.trans < c.ert) return samples;
    }
    reached_end = r.k1[sp] == r.k_full;
  }
  if (reached_end) trace_tail_shaded(c, r, prev, st, samples);
  return samples;
}

// [SECTION] Shaded `reference`
//
// Double precision at every sub-step: the value and the gradient by trilinear interpolation of
// the grid's samples and of their central differences (world units, one-sided on the faces:
// the precomputed gradients' definition, unquantised), the same light model in double.

namespace {

// The slab test of render.cpp's unshaded reference, against the box [0, n-1].
bool intersect_box_voxels(const double o[3], const double d[3], const int n[3], double& t_in, double& t_out) {
  t_in = 0, t_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double hi = n[a] - 1;
    if (std::abs(d[a]) < 1e-300) {
      if (o[a] < 0 || o[a] > hi) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double t1 = (0 - o[a]) * inv, t2 = (hi - o[a]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  return t_out > t_in;
}

}  // namespace

bool clip_to_piece(const KernelContext& c, const double ov[3], const double dv[3], double& t_in, double& t_out) {
  if (!c.opts.piece) return true;
  const RenderOptions::Piece& pc = *c.opts.piece;
  for (int a = 0; a < 3; ++a) {
    const double lo = (pc.own_lo[a] - c.box_min[a]) / c.spacing[a], hi = (pc.own_hi[a] - c.box_min[a]) / c.spacing[a];
    if (std::abs(dv[a]) < 1e-300) {
      if (!(ov[a] >= lo && ov[a] < hi)) return false;
      continue;
    }
    double t1 = (lo - ov[a]) / dv[a], t2 = (hi - ov[a]) / dv[a];
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1), t_out = std::min(t_out, t2);
    if (!(t_out > t_in)) return false;
  }
  return true;
}

namespace {

struct RefLight {
  Vec3 l, h;
  double ka, kd, ks, p;
};

// Value and gradient at voxel coordinates p; mag: the trilinear interpolation of the corners'
// gradient magnitudes (data units per world unit).
double sample_grad_reference(const KernelContext& c, const double p[3], double g[3], double& mag) {
  const Volume& v = c.volume->volume();
  const int n[3] = {c.nx, c.ny, c.nz};
  int i[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double q = std::clamp(p[a], 0.0, double(n[a] - 1));
    i[a] = std::min(int(q), n[a] - 2);
    f[a] = q - i[a];
  }
  double val = 0;
  g[0] = g[1] = g[2] = 0;
  mag = 0;
  for (int k = 0; k < 8; ++k) {
    const int x[3] = {i[0] + (k & 1), i[1] + ((k >> 1) & 1), i[2] + (k >> 2)};
    const double w = ((k & 1) ? f[0] : 1 - f[0]) * ((k & 2) ? f[1] : 1 - f[1]) * ((k & 4) ? f[2] : 1 - f[2]);
    val += w * v.value(v.index(x[0], x[1], x[2]));
    double gc[3];
    for (int a = 0; a < 3; ++a) {
      int lo[3] = {x[0], x[1], x[2]}, hi[3] = {x[0], x[1], x[2]};
      if (x[a] > 0) --lo[a];
      if (x[a] + 1 < n[a]) ++hi[a];
      const double d = v.value(v.index(hi[0], hi[1], hi[2])) - v.value(v.index(lo[0], lo[1], lo[2]));
      gc[a] = d / double(hi[a] - lo[a]) / v.spacing[a];
      g[a] += w * gc[a];
    }
    mag += w * std::sqrt(gc[0] * gc[0] + gc[1] * gc[1] + gc[2] * gc[2]);
  }
  return val;
}

}  // namespace

void reference_ray_shaded(const KernelContext& c, int px, int py, double col[3], double& trans, TileStats& stats) {
  const Scene& scene = *c.scene;
  const TransferFunction& tf = scene.tf;
  const Shading& sh = c.opts.shading;
  RefLight L;
  {
    const Vec3 view = -c.camera.forward;
    L.l = view;
    if (!sh.headlight) {
      const double az = sh.light_azimuth * M_PI / 180, el = sh.light_elevation * M_PI / 180;
      L.l = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    }
    const Vec3 h = L.l + view;
    L.h = length(h) > 1e-9 ? normalize(h) : L.l;
    L.ka = sh.ambient, L.kd = sh.diffuse, L.ks = sh.specular, L.p = sh.specular_power;
  }
  const double min_spacing = std::min({c.spacing[0], c.spacing[1], c.spacing[2]});
  const double h_max = c.opts.reference_step * min_spacing;
  const int n[3] = {c.nx, c.ny, c.nz};
  Vec3 o, d;
  c.camera.ray(px, py, c.opts.width, c.opts.height, o, d);
  double ov[3], dv[3];
  for (int a = 0; a < 3; ++a) ov[a] = (o[a] - c.box_min[a]) / c.spacing[a], dv[a] = d[a] / c.spacing[a];
  col[0] = col[1] = col[2] = 0, trans = 1;
  double t_in = 0, t_out = 0;
  if (!intersect_box_voxels(ov, dv, n, t_in, t_out) || !clip_to_piece(c, ov, dv, t_in, t_out)) return;
  const double len = t_out - t_in;
  stats.nominal += len / c.step;
  const long steps = std::max(1L, long(std::ceil(len / h_max)));
  const double h = len / double(steps);
  for (long i = 0; i < steps && trans > 1e-9; ++i) {
    const double t = t_in + (double(i) + 0.5) * h;
    const double p[3] = {ov[0] + t * dv[0], ov[1] + t * dv[1], ov[2] + t * dv[2]};
    double g[3], mag;
    const double s = sample_grad_reference(c, p, g, mag);
    ++stats.samples;
    if (scene.threshold && s < *scene.threshold) continue;
    double tau = tf.tau(s);
    if (sh.gradient_opacity)
      tau *= std::clamp((mag - sh.gradient_lo) / (sh.gradient_hi - sh.gradient_lo), 0.0, 1.0);
    if (tau <= 0) continue;
    const double alpha = -std::expm1(-tau * h);
    const double gl = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double D = L.ka, S = 0;
    if (gl > 0) {
      const Vec3 nv{g[0] / gl, g[1] / gl, g[2] / gl};
      D += L.kd * std::abs(dot(nv, L.l));
      S = L.ks * std::pow(std::min(1.0, std::abs(dot(nv, L.h))), L.p);
    }
    const auto rgb = tf.rgb(s);
    for (int k = 0; k < 3; ++k) col[k] += trans * (rgb[size_t(k)] * D + S) * alpha;
    trans *= 1 - alpha;
  }
}

}  // namespace tauview
