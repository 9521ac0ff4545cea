// Shaded sampling and segment classification (scalar reference of the SIMD kernels' shaded
// loop). The light model is lighting.h's; the kernel context's shading fields are kernel.h's.
//
// A sample brings its value and its gradient: trilinear interpolation of the volume's
// precomputed central differences, scaled (PreparedVolume::shaded8/16), or, as the low-memory
// fallback, the analytic gradient of the trilinear cell. Its lighting {D, S} is computed once
// and reused as the front of the next segment.
//
// How a segment from s_f (front) to s_b (back) is lit, with lighting linear between its ends
// (Lum et al. 2004, "interpolated"), or one lighting from the sum of both ends' gradients
// ("constant"; then D_f = D_b, S_f = S_b). Interpolated: the gradient g, not the normal, is
// what varies linearly from g_f to g_b, so the normal at x in [0, 1] lies between the ends'
// with weight t(x) = x |g_b| / ((1 - x) |g_f| + x |g_b|) (exact for parallel g_f, g_b), and the
// lighting is taken linear in t. A segment's emission-weighted x is w = B / A (below), and
// t(w) = r w with r = A |g_b| / ((A - B) |g_f| + B |g_b|) (magnitude_ratio()): every back
// weight below is multiplied by r (and clamped to its total). Lum's weights as they are (t = x)
// give a weak end, such as a segment's end outside a thin shell, half the say where it has
// almost none: docs/lighting.md has the measurements.
//   standard:     the point sample: {D c alpha + S alpha, alpha} at s_b.
//   1D methods:   colour = d/Delta int c tau (D_f + (D_b - D_f) (s - s_f)/Delta) ds
//                 = (A - B) D_f + B D_b, with A the summed table's average (eq. 1/2) and
//                 B = ((M(s_b) - M(s_f)) / Delta - s_f A) / Delta from the first-moment table M
//                 (clamped into [0, A]: rounding of M, a sum over the whole table, must not move
//                 the weight outside the segment), then times r (above); the specular adds
//                 alpha (S_f + w (S_b - S_f)) with w = B_T / A_T, the opacity's weight.
//                 |Delta| < kMinMomentDelta (and every partial last segment of the same kind)
//                 takes the limit B = A / 2.
//   preint-full:  the self-attenuated 2D table's {C, alpha} and its back-weighted companion
//                 {C_b, alpha_b} (tables.h full_back), times r from alpha and alpha_b:
//                 (C - C_b) D_f + C_b D_b + S_f (alpha - alpha_b) + S_b alpha_b; a scene
//                 without the companion takes the trapezoid C (D_f + D_b) / 2 +
//                 alpha (S_f + S_b) / 2. Its partial last segment is 1D.
#pragma once

#include "kernel.h"

namespace tauview {

struct LitSample {
  float s = 0;
  float g[3] = {0, 0, 0};
  float D = 0, S = 0;
  float m = 0;  // |g| (interpolated segment lighting)
  float f = 1;  // gradient opacity's factor (1 when it is off)
};

// Value (table coordinate, as sample_at) and gradient at voxel coordinates; with mag, also the
// gradient magnitude for gradient opacity (data units per world unit).
inline float sample_grad_at(const KernelContext& c, float x, float y, float z, float g[3], float* mag = nullptr) {
  int ix, iy, iz;
  float fx, fy, fz;
  cell_coord(x, c.nx, ix, fx);
  cell_coord(y, c.ny, iy, fy);
  cell_coord(z, c.nz, iz, fz);
  const size_t base = (size_t(iz) * c.ny + size_t(iy)) * c.nx + size_t(ix);
  const size_t sx = 1, sy = size_t(c.nx), sz = size_t(c.nx) * c.ny;
  const size_t idx[8] = {base, base + sx, base + sy, base + sx + sy, base + sz, base + sx + sz, base + sy + sz,
                         base + sx + sy + sz};
  float v[8];
  if (c.shaded8 || c.shaded16) {
    float q[3][8];
    for (int k = 0; k < 8; ++k) {
      if (c.shaded8) {
        const uint32_t w = c.shaded8[idx[k]];
        v[k] = float(w & 0xFF);
        for (int a = 0; a < 3; ++a) q[a][k] = float(int8_t(uint8_t(w >> (8 * (a + 1)))));
      } else {
        const uint64_t w = c.shaded16[idx[k]];
        v[k] = float(w & 0xFFFF);
        for (int a = 0; a < 3; ++a) q[a][k] = float(int16_t(uint16_t(w >> (16 * (a + 1)))));
      }
    }
    // Stored per voxel (prepared_volume.h): to world units after the interpolation.
    for (int a = 0; a < 3; ++a) g[a] = sample_corners(q[a], fx, fy, fz) * c.grad_scale[a];
    if (mag) {
      float m[8];
      for (int k = 0; k < 8; ++k) m[k] = float(c.gmag16[idx[k]]);
      *mag = sample_corners(m, fx, fy, fz) * c.gmag_scale;
    }
  } else {
    if (c.red8) {
      const uint64_t w = c.red8[(size_t(iz) * (c.ny - 1) + size_t(iy)) * (c.nx - 1) + size_t(ix)];
      for (int k = 0; k < 8; ++k) v[k] = float((w >> (8 * k)) & 0xFF);
    } else if (c.red16) {
      const uint16_t* p = c.red16 + ((size_t(iz) * (c.ny - 1) + size_t(iy)) * (c.nx - 1) + size_t(ix)) * 8;
      for (int k = 0; k < 8; ++k) v[k] = float(p[k]);
    } else if (c.data8) {
      for (int k = 0; k < 8; ++k) v[k] = float(c.data8[idx[k]]);
    } else {
      for (int k = 0; k < 8; ++k) v[k] = float(c.data16[idx[k]]);
    }
    // The trilinear cell's own gradient: per axis, the corner differences along it,
    // interpolated over the other two fractions.
    const float dx[4] = {v[1] - v[0], v[3] - v[2], v[5] - v[4], v[7] - v[6]};
    const float dy[4] = {v[2] - v[0], v[3] - v[1], v[6] - v[4], v[7] - v[5]};
    const float dz[4] = {v[4] - v[0], v[5] - v[1], v[6] - v[2], v[7] - v[3]};
    g[0] = lerp(lerp(dx[0], dx[1], fy), lerp(dx[2], dx[3], fy), fz) * c.grad_scale[0];
    g[1] = lerp(lerp(dy[0], dy[1], fx), lerp(dy[2], dy[3], fx), fz) * c.grad_scale[1];
    g[2] = lerp(lerp(dz[0], dz[1], fx), lerp(dz[2], dz[3], fx), fy) * c.grad_scale[2];
    if (mag) *mag = std::sqrt((g[0] * g[0] + g[1] * g[1]) + g[2] * g[2]) * c.value_scale;
  }
  const float s = sample_corners(v, fx, fy, fz);
  return std::clamp(s * c.coord_scale + c.coord_offset, 0.0f, c.table_top);
}

inline void lit_sample_at(const KernelContext& c, float x, float y, float z, LitSample& out) {
  if (c.light.go) {
    float mag;
    out.s = sample_grad_at(c, x, y, z, out.g, &mag);
    out.f = gradient_opacity_factor(c.light, mag);
  } else {
    out.s = sample_grad_at(c, x, y, z, out.g);
  }
  light_sample(c.light, out.g, out.D, out.S, &out.m);
}

inline void lit_sample_k(const KernelContext& c, const RaySetup& r, int k, LitSample& out) {
  const float t = r.t0 + float(k) * c.step;
  lit_sample_at(c, r.ox + t * r.dx, r.oy + t * r.dy, r.oz + t * r.dz, out);
}

// The moment term B of a segment (see the header comment), given its average A.
inline void preint_moment(const BakedTables& t, float sf, float sb, const Rgba& A, float B[4]) {
  const float delta = sb - sf;
  if (!(std::abs(delta) >= kMinMomentDelta)) {
    B[0] = A.r * 0.5f, B[1] = A.g * 0.5f, B[2] = A.b * 0.5f, B[3] = A.a * 0.5f;
    return;
  }
  const Rgba mf = table_lerp(t.moment.data(), t.size, sf), mb = table_lerp(t.moment.data(), t.size, sb);
  const float inv = 1.0f / delta;
  const float a[4] = {A.r, A.g, A.b, A.a};
  const float m[4] = {mb.r - mf.r, mb.g - mf.g, mb.b - mf.b, mb.a - mf.a};
  for (int ch = 0; ch < 4; ++ch) B[ch] = std::clamp((m[ch] * inv - sf * a[ch]) * inv, 0.0f, a[ch]);
}

// The interpolated lighting's r (header comment) of a segment with total weight a, back
// weight ab (w = ab / a) and end magnitudes mf, mb: t(w) / w. 1 (Lum's weight) when the weights
// vanish or an end has no gradient: such an end lies in a plateau, where the gradient stays
// zero for a stretch instead of growing linearly towards the other end, and the reference is
// ambient only there too (measured on the Table 1 scene: docs/lighting.md). The SIMD kernels'
// magnitude_ratio_v() performs the same operations.
inline float magnitude_ratio(float a, float ab, float mf, float mb) {
  const float den = (a - ab) * mf + ab * mb;
  return den > 0.0f && std::min(mf, mb) > 0.0f ? a * mb / den : 1.0f;
}

// The opacity of a 1D pre-integrated segment of optical depth x (classify_segment()'s).
inline float segment_alpha(Method m, float x) {
  switch (m) {
    case Method::preint: return alpha_four_lines(x);
    case Method::preint_simple: return std::min(x, 1.0f);
    default: return one_minus_exp_neg(x);  // preint-exact, and preint-full's partial segment
  }
}

// Gradient opacity on a segment whose opacity is out.a and colour out.rgb (any self-attenuated
// form: a point sample, preint-full's table): the extinction scaled by fo, so alpha' = 1 - (1 -
// alpha)^fo, and the colour keeps its ratio to the opacity.
inline void scale_segment(Rgba& out, float fo) {
  const float a = scale_alpha(out.a, fo);
  const float k = out.a > 0.0f ? a / out.a : 0.0f;
  out = {out.r * k, out.g * k, out.b * k, a};
}

// classify_segment() lit: front f (previous sample), back b (current). frac < 1: the partial
// last segment. With gradient opacity, the extinction is scaled by b.f (standard) or the mean
// of both ends' f.
inline bool classify_segment_shaded(const KernelContext& c, Method m, const LitSample& f, const LitSample& b,
                                    float frac, Rgba& out) {
  Rgba e;
  if (!classify_segment(c, m, f.s, b.s, frac, e)) return false;
  if (m == Method::standard) {
    out = {e.r * b.D + e.a * b.S, e.g * b.D + e.a * b.S, e.b * b.D + e.a * b.S, e.a};
    if (c.light.go) scale_segment(out, b.f);
    return true;
  }
  float Df = f.D, Db = b.D, Sf = f.S, Sb = b.S;
  const bool constant = c.opts.shading.segments == SegmentLighting::constant;
  if (constant) {
    const float g[3] = {f.g[0] + b.g[0], f.g[1] + b.g[1], f.g[2] + b.g[2]};
    light_sample(c.light, g, Df, Sf);
    Db = Df, Sb = Sf;
  }
  const float fo = (f.f + b.f) * 0.5f;
  if (m == Method::preint_full && frac == 1.0f) {
    if (c.tables->full_back.empty()) {  // no lit companion table: the trapezoid
      const float D = (Df + Db) * 0.5f, S = (Sf + Sb) * 0.5f;
      out = {e.r * D + e.a * S, e.g * D + e.a * S, e.b * D + e.a * S, e.a};
    } else {
      // Lum et al. with self-attenuation: the back-weighted 2D table (tables.h full_back).
      Rgba k = full_lookup(c.tables->full_back.data(), c.tables->size, f.s, b.s);
      if (!constant) {
        const float r = magnitude_ratio(e.a, k.a, f.m, b.m);
        k = {std::min(k.r * r, e.r), std::min(k.g * r, e.g), std::min(k.b * r, e.b), std::min(k.a * r, e.a)};
      }
      const float spec = Sf * (e.a - k.a) + Sb * k.a;
      out = {(e.r - k.r) * Df + k.r * Db + spec, (e.g - k.g) * Df + k.g * Db + spec,
             (e.b - k.b) * Df + k.b * Db + spec, e.a};
    }
    if (c.light.go) scale_segment(out, fo);
    return true;
  }
  // e = {A frac, alpha}: A again, for the moment weights. Gradient opacity scales A (the
  // average extinction-weighted colour and the extinction) by fo, so the opacity is the
  // method's of A.a frac fo: exactly the 1D model with tau scaled.
  const Rgba A = preint_average(c.tables->summed.data(), c.tables->size, std::min(f.s, b.s), std::max(f.s, b.s));
  float B[4];
  preint_moment(*c.tables, f.s, b.s, A, B);
  if (!constant) {
    const float r = magnitude_ratio(A.a, B[3], f.m, b.m);
    B[0] = std::min(B[0] * r, A.r), B[1] = std::min(B[1] * r, A.g), B[2] = std::min(B[2] * r, A.b);
    B[3] = std::min(B[3] * r, A.a);
  }
  const float w = A.a > 0.0f ? B[3] / A.a : 0.5f;
  float scale = frac;
  if (c.light.go) e.a = segment_alpha(m, A.a * frac * fo), scale = frac * fo;
  const float spec = e.a * (Sf + w * (Sb - Sf));
  out = {((A.r - B[0]) * Df + B[0] * Db) * scale + spec, ((A.g - B[1]) * Df + B[1] * Db) * scale + spec,
         ((A.b - B[2]) * Df + B[2] * Db) * scale + spec, e.a};
  return true;
}

// trace_tail() lit.
inline void trace_tail_shaded(const KernelContext& c, const RaySetup& r, const LitSample& last, RayState& st,
                              uint64_t& samples) {
  if (r.tail <= 0 || st.trans < c.ert) return;
  LitSample b;
  lit_sample_at(c, r.ox + r.t_tail * r.dx, r.oy + r.t_tail * r.dy, r.oz + r.t_tail * r.dz, b);
  ++samples;
  Rgba seg;
  if (classify_segment_shaded(c, c.opts.method, last, b, r.tail, seg)) st.add(seg);
}

// trace_ray_scalar() lit (render_shading.cpp).
uint64_t trace_ray_scalar_shaded(const KernelContext& c, const RaySetup& r, RayState& st);
// tile_reference()'s shaded ray (render_shading.cpp): colour and translucency of pixel (px, py).
void reference_ray_shaded(const KernelContext& c, int px, int py, double col[3], double& trans, TileStats& stats);
// `reference`'s ray in voxel coordinates (o + t d, t in [t_in, t_out]) clipped to the own box
// of c.opts.piece (a no-op without one); false when nothing is left (render_shading.cpp).
bool clip_to_piece(const KernelContext& c, const double ov[3], const double dv[3], double& t_in, double& t_out);
// Sets c's shading fields from c.opts, c.volume and c.camera (render_shading.cpp).
void setup_shading(KernelContext& c);

}  // namespace tauview
