// The contract between render() and the tile kernels (scalar reference and SIMD targets).
//
// [SECTION] Ray set-up: shared by every kernel, so that all of them sample the same positions.
// [SECTION] Scalar segment classification and compositing: the reference the SIMD kernels are
//           tested against, and the code they call for each ray's partial last segment.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "alpha.h"
#include "lighting.h"
#include "render.h"

namespace tauview {

// The frame's rays in float, precomputed once per frame from the double camera (make_ray_frame):
// pixel (px, py) has, in voxel coordinates,
//   perspective: origin o, direction (v / |v|) * inv_spacing with v = (a + px b) + py c
//                (world space; a, b, c fold Camera::ray's pixel mapping into two slopes);
//   ortho:       origin (a + px b) + py c, direction dir.
// Every kernel builds its rays with exactly these float operations (scalar setup_ray and the
// SIMD packets alike), so all of them march the same positions; world t is the distance along
// the ray, as with Camera::ray.
struct RayFrame {
  bool ortho = false;
  float a[3] = {}, b[3] = {}, c[3] = {};
  float o[3] = {};    // perspective: the camera position in voxel coordinates
  float dir[3] = {};  // ortho: the direction in voxel coordinates
  float inv_spacing[3] = {1, 1, 1};
  float hi[3] = {};   // the box is [0, n - 1] per axis
  // RenderOptions::piece in voxel coordinates (own may be infinite): setup_ray's rule.
  bool piece = false;
  float whole_lo[3] = {}, whole_hi[3] = {}, own_lo[3] = {}, own_hi[3] = {};
};

// Everything a tile kernel reads; immutable during a frame.
struct KernelContext {
  const Scene* scene = nullptr;
  const PreparedVolume* volume = nullptr;
  const BakedTables* tables = nullptr;
  const EmptySpaceMap* ess = nullptr;  // null when ESS is off
  Camera camera;
  RayFrame rays;
  RenderOptions opts;
  int nx = 0, ny = 0, nz = 0;
  const uint8_t* data8 = nullptr;        // plain samples (one of data8/data16)
  const uint16_t* data16 = nullptr;
  const uint64_t* red8 = nullptr;        // redundant layout when opts.layout == redundant
  const uint16_t* red16 = nullptr;
  double spacing[3] = {1, 1, 1};
  double box_min[3] = {0, 0, 0};
  float step = 1;
  float ert = 0;
  float threshold = -1;  // table coordinate; -1 when off or not skipping
  float table_top = 255;  // size - 1
  float coord_scale = 1, coord_offset = 0;
  // Shading (lighting.h, kernel_shading.h), when opts.shading.on: gradients from the volume's
  // shading layout (shaded8/16: value and gradient per voxel; a shaded frame reads its values
  // there too, whatever opts.layout says), or, where that layout would not fit
  // opts.gradient_budget, the analytic gradient of each trilinear cell of the samples above.
  bool shade = false;
  LightSetup light;
  const uint32_t* shaded8 = nullptr;
  const uint64_t* shaded16 = nullptr;
  float grad_scale[3] = {1, 1, 1};  // gradients (stored or cell): voxel -> world units (1 / spacing)
  // Gradient opacity (light.go): the magnitudes (PreparedVolume::gradient_magnitude16, with
  // the precomputed gradients) and their unit (data units per world unit per count); the cell
  // gradient's magnitude is |g| value_scale.
  const uint16_t* gmag16 = nullptr;
  float gmag_scale = 0, value_scale = 1;
  // ESS screen coverage (SIMD kernels): per block of kCoverageBlock^2 pixels, the range of ray
  // parameters t (world distance along the ray) at which its rays can meet a non-empty
  // macrocell: {t_min, t_max}, empty (t_min > t_max) when the projections of those cells' boxes,
  // padded by a pixel, miss the block. The macrocell walk of its rays starts and ends there.
  // Null: walk every ray through the whole box.
  // When the ranges come from the map's own cells (coverage_walk false), a packet samples its
  // block's whole range; otherwise (coarser cells) its rays walk the map within it.
  // The ranges come in coverage_parts copies, coverage_stride floats apart (their union counts).
  const float* coverage = nullptr;
  int coverage_w = 0;
  int coverage_parts = 1;
  size_t coverage_stride = 0;
  bool coverage_walk = true;
  // The pixel lattice (RenderOptions): tiles, packets and `out` are in compact pixels (out_w
  // wide); compact pixel (x, y) is camera pixel (lat_x + lat_s x, lat_y + lat_s y) of the
  // opts.width x opts.height image. The ESS coverage blocks are compact blocks too.
  int out_w = 0;
  int lat_s = 1, lat_x = 0, lat_y = 0;
};

// The ESS screen coverage of a frame (kernel.h, ess_coverage_plan() and _part()): ranges holds
// `parts` copies (one per part, the kernels take their union) of {t_min, t_max} per block of
// kCoverageBlock^2 pixels, row-major, bw x bh blocks; cell and gx, gy, gz, empty are the
// macrocell level it is projected from; the rest is per-frame set-up and scratch.
struct Coverage {
  std::vector<float> ranges;
  int parts = 0, bw = 0, bh = 0;
  int cell = 0, gx = 0, gy = 0, gz = 0;
  const uint8_t* empty = nullptr;
  Vec3 r_l, r_x, r_y;
  double x0 = 0, y0 = 0;
  std::vector<std::vector<double>> lattice;  // per part
};

inline constexpr int kCoverageBlock = 4;  // pixels; every SIMD packet lies inside one block

// The coverage of c (c.ess, camera, image size) into cov (render.h), in `parts` pieces that
// threads compute side by side: ess_coverage_plan() picks the macrocell level and sizes cov
// (false: no coverage), ess_coverage_part() computes piece `part` (render.cpp).
// ess_coverage() is both, in one piece.
bool ess_coverage_plan(const KernelContext& c, Coverage& cov, int parts);
void ess_coverage_part(const KernelContext& c, Coverage& cov, int part);
bool ess_coverage(const KernelContext& c, Coverage& cov);

struct Tile {
  int x0, y0, x1, y1;
};

struct TileStats {
  uint64_t samples = 0;
  double nominal = 0;
};

// out points at the frame's rgba; kernels write pixels of the tile only.
using TileKernel = void (*)(const KernelContext&, const Tile&, float* out, TileStats& stats);

// [SECTION] Ray set-up

inline constexpr int kMaxSpans = 16;

// Sample k of a ray sits at t = t0 + k * step (world units) and, in voxel coordinates, at
// origin + t * dir. A span (k0, k1] means: take sample k0 as the previous sample, then composite
// segments k0+1 .. k1. When the last span ends at k_full and tail > 0, one more segment of
// fraction `tail` of a step reaches the exit point t_tail.
struct RaySetup {
  bool hit = false;
  float ox = 0, oy = 0, oz = 0;
  float dx = 0, dy = 0, dz = 0;
  float t0 = 0;
  float t_tail = 0;
  float tail = 0;     // fraction of a step in [0, 1)
  int k_full = 0;     // number of full segments in the box
  int spans = 0;
  int k0[kMaxSpans] = {}, k1[kMaxSpans] = {};
  float nominal = 0;  // in-box length / step
};

// Fills c.rays from c.camera, c.opts (image size), c.box_min, c.spacing and c.nx/ny/nz.
void make_ray_frame(KernelContext& c);

// RenderOptions::piece: the samples of the ray (origin o, direction d, voxel coordinates) that
// this piece composites, as r.t0, k_full, tail and t_tail; false when there are none.
bool piece_range(const RayFrame& f, const float o[3], const float d[3], float step, RaySetup& r);

// Builds the set-up for pixel (px, py); with ctx.ess, spans cover only non-empty macrocells
// (padded by one sample each side), so skipping can only remove exactly-zero segments.
void setup_ray(const KernelContext& ctx, int px, int py, RaySetup& ray);

// [SECTION] Sampling (scalar)

// Trilinear interpolation at voxel coordinates, in a fixed order of float operations that the
// SIMD kernels reproduce: lerp along x, then y, then z. Returns the table coordinate.
inline float lerp(float a, float b, float f) { return a + f * (b - a); }

inline float sample_corners(const float c[8], float fx, float fy, float fz) {
  float c00 = lerp(c[0], c[1], fx), c10 = lerp(c[2], c[3], fx);
  float c01 = lerp(c[4], c[5], fx), c11 = lerp(c[6], c[7], fx);
  float c0 = lerp(c00, c10, fy), c1 = lerp(c01, c11, fy);
  return lerp(c0, c1, fz);
}

// Cell index and fraction along one axis: position clamped into [0, n-1], cell in [0, n-2].
inline void cell_coord(float p, int n, int& i, float& f) {
  p = std::clamp(p, 0.0f, float(n - 1));
  i = std::min(int(p), n - 2);
  f = p - float(i);
}

inline float sample_at(const KernelContext& c, float x, float y, float z) {
  int ix, iy, iz;
  float fx, fy, fz;
  cell_coord(x, c.nx, ix, fx);
  cell_coord(y, c.ny, iy, fy);
  cell_coord(z, c.nz, iz, fz);
  float v[8];
  if (c.red8) {
    uint64_t w = c.red8[(size_t(iz) * (c.ny - 1) + size_t(iy)) * (c.nx - 1) + size_t(ix)];
    for (int k = 0; k < 8; ++k) v[k] = float((w >> (8 * k)) & 0xFF);
  } else if (c.red16) {
    const uint16_t* p = c.red16 + ((size_t(iz) * (c.ny - 1) + size_t(iy)) * (c.nx - 1) + size_t(ix)) * 8;
    for (int k = 0; k < 8; ++k) v[k] = float(p[k]);
  } else {
    size_t base = (size_t(iz) * c.ny + size_t(iy)) * c.nx + size_t(ix);
    size_t sx = 1, sy = size_t(c.nx), sz = size_t(c.nx) * c.ny;
    size_t idx[8] = {base, base + sx, base + sy, base + sx + sy, base + sz, base + sx + sz, base + sy + sz,
                     base + sx + sy + sz};
    if (c.data8)
      for (int k = 0; k < 8; ++k) v[k] = float(c.data8[idx[k]]);
    else
      for (int k = 0; k < 8; ++k) v[k] = float(c.data16[idx[k]]);
  }
  float s = sample_corners(v, fx, fy, fz);
  return std::clamp(s * c.coord_scale + c.coord_offset, 0.0f, c.table_top);
}

inline float sample_k(const KernelContext& c, const RaySetup& r, int k) {
  float t = r.t0 + float(k) * c.step;
  return sample_at(c, r.ox + t * r.dx, r.oy + t * r.dy, r.oz + t * r.dz);
}

// [SECTION] Segment classification (scalar reference)

// Below this |s_max - s_min| (in table entries) the segment takes the limit of eq. (1)/(2),
// computed from the slopes of the summed table's cells instead of a difference of T: the slope
// of the cell both ends lie in, or, when the segment straddles an entry, the two cells' slopes
// weighted by the parts of the segment in each (what eq. (1) gives exactly for the piecewise
// linear T, so the two branches meet at the cut-off). Float rounding of T, divided by a tiny
// difference, would otherwise dominate.
inline constexpr float kMinDelta = 1.0f / 16.0f;
// Shading (kernel_shading.h): below this |s_b - s_f| (table entries) the moment weight takes its
// limit 1/2: the float cancellation in B grows as 1 / Delta^2, while the lighting changes little
// within one entry.
inline constexpr float kMinMomentDelta = 1.0f;

// Linear interpolation in a table at coordinate u in [0, size-1].
inline Rgba table_lerp(const Rgba* t, int size, float u) {
  int i = std::min(int(u), size - 2);
  float f = u - float(i);
  const Rgba& a = t[i];
  const Rgba& b = t[i + 1];
  return {lerp(a.r, b.r, f), lerp(a.g, b.g, f), lerp(a.b, b.b, f), lerp(a.a, b.a, f)};
}

// eq. (1)/(2) averages: {C, x} of the segment with d folded in, x the optical depth.
inline Rgba preint_average(const Rgba* summed, int size, float smin, float smax) {
  float delta = smax - smin;
  if (delta < kMinDelta) {
    int ilo = std::min(int(smin), size - 2), ihi = std::min(int(smax), size - 2);
    const Rgba &a = summed[ilo], &b = summed[ilo + 1];
    Rgba lo = {b.r - a.r, b.g - a.g, b.b - a.b, b.a - a.a};
    if (ihi == ilo) return lo;
    const Rgba &c = summed[ihi], &e = summed[ihi + 1];
    Rgba hi = {e.r - c.r, e.g - c.g, e.b - c.b, e.a - c.a};
    // The share of the segment above the entry ihi, in [0, 1].
    float w = std::min((smax - float(ihi)) / delta, 1.0f);
    return {lo.r + (hi.r - lo.r) * w, lo.g + (hi.g - lo.g) * w, lo.b + (hi.b - lo.b) * w, lo.a + (hi.a - lo.a) * w};
  }
  Rgba hi = table_lerp(summed, size, smax), lo = table_lerp(summed, size, smin);
  float inv = 1.0f / delta;
  return {(hi.r - lo.r) * inv, (hi.g - lo.g) * inv, (hi.b - lo.b) * inv, (hi.a - lo.a) * inv};
}

// Bilinear lookup in preint-full's 2D table (front = previous sample, back = current).
inline Rgba full_lookup(const Rgba* full, int size, float sf, float sb) {
  int i = std::min(int(sf), size - 2), j = std::min(int(sb), size - 2);
  float fi = sf - float(i), fj = sb - float(j);
  const Rgba* r0 = full + size_t(i) * size;
  const Rgba* r1 = r0 + size;
  auto bl = [&](float Rgba::*ch) {
    float a = lerp(r0[j].*ch, r0[j + 1].*ch, fj), b = lerp(r1[j].*ch, r1[j + 1].*ch, fj);
    return lerp(a, b, fi);
  };
  return {bl(&Rgba::r), bl(&Rgba::g), bl(&Rgba::b), bl(&Rgba::a)};
}

// The colour and opacity of the segment from s_prev to s_cur covering `frac` of a step
// (frac = 1 for all but a ray's last segment). Returns false when the threshold skips it.
inline bool classify_segment(const KernelContext& c, Method m, float s_prev, float s_cur, float frac, Rgba& out) {
  const BakedTables& t = *c.tables;
  float smax = std::max(s_prev, s_cur), smin = std::min(s_prev, s_cur);
  if (m == Method::standard) {
    if (s_cur < c.threshold) return false;
    if (frac == 1.0f) {
      out = table_lerp(t.point.data(), t.size, s_cur);
    } else {
      Rgba ct = table_lerp(t.color_tau.data(), t.size, s_cur);
      float alpha = one_minus_exp_neg(ct.a * frac);
      out = {ct.r * alpha, ct.g * alpha, ct.b * alpha, alpha};
    }
    return true;
  }
  if (smax < c.threshold) return false;
  if (m == Method::preint_full && frac == 1.0f) {
    out = full_lookup(t.full.data(), t.size, s_prev, s_cur);
    return true;
  }
  Rgba e = preint_average(t.summed.data(), t.size, smin, smax);
  float x = e.a * frac;
  float alpha;
  switch (m) {
    case Method::preint: alpha = alpha_four_lines(x); break;
    case Method::preint_simple: alpha = std::min(x, 1.0f); break;
    default: alpha = one_minus_exp_neg(x); break;  // preint-exact, and preint-full's partial segment
  }
  out = {e.r * frac, e.g * frac, e.b * frac, alpha};
  return true;
}

// Front-to-back compositing state of one ray.
struct RayState {
  float r = 0, g = 0, b = 0, trans = 1;
  void add(const Rgba& s) {
    r = r + trans * s.r;
    g = g + trans * s.g;
    b = b + trans * s.b;
    trans = trans * (1.0f - s.a);
  }
};

// The whole scalar ray loop for one ray (the reference every faster path is tested against).
// Returns the number of samples taken.
uint64_t trace_ray_scalar(const KernelContext& c, const RaySetup& r, RayState& st);

// The partial last segment of a ray whose span reaches k_full, from sample s_last; shared by the
// SIMD kernels so that every path treats it identically.
inline void trace_tail(const KernelContext& c, const RaySetup& r, float s_last, RayState& st, uint64_t& samples) {
  if (r.tail <= 0 || st.trans < c.ert) return;
  float s = sample_at(c, r.ox + r.t_tail * r.dx, r.oy + r.t_tail * r.dy, r.oz + r.t_tail * r.dz);
  ++samples;
  Rgba seg;
  if (classify_segment(c, c.opts.method, s_last, s, r.tail, seg)) st.add(seg);
}

inline void store_pixel(float* out, int width, int px, int py, const RayState& st) {
  float* p = out + (size_t(py) * width + px) * 4;
  p[0] = st.r, p[1] = st.g, p[2] = st.b, p[3] = 1.0f - st.trans;
}

// Kernels.
void tile_scalar(const KernelContext& c, const Tile& tile, float* out, TileStats& stats);
void tile_reference(const KernelContext& c, const Tile& tile, float* out, TileStats& stats);
// The SIMD kernel for an ISA, or nullptr when this build has none (renderer/simd/).
TileKernel simd_kernel(Isa isa);
// Whether the CPU supports the ISA (CPUID), independent of what was compiled.
bool cpu_supports(Isa isa);

}  // namespace tauview
