// Gradient lighting: the light model every method shares (Blinn-Phong, two-sided, one
// directional light), its per-frame set-up and the float helpers the kernels evaluate it with.
//
// A sample's gradient g (world units) gives n = g / |g|; with the light direction l and the
// half vector h (both unit, world space, pointing away from the surface towards the light and
// the viewer) its lighting is a diffuse factor D = ka + kd |n.l|, which scales the emitted
// colour, and a specular term S = ks |n.h|^p, which adds white in proportion to opacity (as
// VTK's and Lum et al.'s). A zero gradient gives D = ka, S = 0 (ambient only, never NaN).
// The viewer is at infinity along the view direction, so h is one vector per frame.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "alpha.h"
#include "camera.h"

namespace tauview {

// How the pre-integrated methods light a segment (standard lights its point samples).
//   interpolated: Lum et al. 2004, lighting linear between the segment's lit front and back
//                 samples (each sample lit once and reused by the next segment), in the
//                 parameter the normal follows: the gradient is interpolated, not the normal,
//                 so its direction at x (0 front, 1 back) is the ends' blended with weight
//                 t(x) = x |g_b| / ((1 - x) |g_f| + x |g_b|), and the segment takes the lighting
//                 at t of its emission-weighted position (kernel_shading.h, docs/lighting.md);
//   constant:     one lighting per segment from the averaged gradient of its two ends.
enum class SegmentLighting { interpolated, constant };
const char* segment_lighting_name(SegmentLighting s);
SegmentLighting parse_segment_lighting(const std::string& name);  // throws Error

struct Shading {
  bool on = false;
  // VTK's defaults.
  double ambient = 0.1, diffuse = 0.7, specular = 0.2, specular_power = 10;
  // head: a light at the camera that follows it; otherwise fixed in the scene, arriving from
  // (azimuth, elevation) in degrees in the orbit camera's convention (0, 0: from +z).
  bool headlight = true;
  double light_azimuth = 0, light_elevation = 0;
  SegmentLighting segments = SegmentLighting::interpolated;
  // Gradient-magnitude opacity modulation (Slicer's "gradient opacity"), off by default: each
  // sample's extinction is scaled by f = clamp((|g| - lo) / (hi - lo), 0, 1), |g| being the
  // trilinear interpolation of the voxels' central-difference gradient magnitudes in data units
  // per world unit (the cell-gradient fallback: its own gradient's magnitude). lo > 0 makes flat
  // regions transparent; a segment takes the mean of its two ends' f (standard: its sample's).
  bool gradient_opacity = false;
  double gradient_lo = 0, gradient_hi = 1;
  bool operator==(const Shading&) const = default;
};

// "head" or "fixed:AZ,EL"; throws Error otherwise.
void parse_light(const std::string& text, Shading& s);
std::string light_name(const Shading& s);
// "LO,HI" (turns gradient opacity on) or "off"; throws Error otherwise (see validate()).
void parse_gradient_opacity(const std::string& text, Shading& s);
std::string gradient_opacity_name(const Shading& s);  // "off" or "LO,HI"
// Throws Error for a coefficient outside [0, 10], a power outside [1, 128], a non-finite angle,
// or gradient opacity bounds that are not finite with 0 <= lo < hi.
void validate(const Shading& s);

// The per-frame constants of the light model, in float.
struct LightSetup {
  float l[3] = {0, 0, 1}, h[3] = {0, 0, 1};
  float ka = 0.1f, kd = 0.7f, ks = 0.2f, p = 10;
  int p_int = 10;  // p when it is a whole number (then x^p by pow_int), else 0
  // Gradient opacity (Shading::gradient_opacity): f = clamp((|g| - go_lo) go_inv, 0, 1).
  bool go = false;
  float go_lo = 0, go_inv = 1;
};
LightSetup make_light_setup(const Shading& s, const Camera& cam);

// 2^y for y <= 0 (y >= -126 after clamping): rounding reduction and a degree-6 polynomial of
// e^(r ln 2), relative error below 2e-7. The SIMD kernels' pow_v() performs the same float
// operations in the same order.
inline float exp2_neg(float y) {
  y = std::max(y, -126.0f);
  const float n = std::nearbyint(y);
  const float r = (y - n) * 0.693147180559945f;
  const float q = exp_poly6(r);
  const uint32_t bits = uint32_t(int32_t(n) + 127) << 23;
  float two_n;
  std::memcpy(&two_n, &bits, sizeof two_n);
  return q * two_n;
}

// log2(x) for normal x > 0: x = m 2^e with m in [sqrt(1/2), sqrt(2)), ln m by the odd series of
// atanh in t = (m - 1) / (m + 1) to t^9 (|t| < 0.172: error below 1e-9).
inline float log2_pos(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  int e = int((bits >> 23) & 0xFF) - 127;
  const uint32_t mb = (bits & 0x7FFFFFu) + 0x3F800000u;
  float m;
  std::memcpy(&m, &mb, sizeof m);
  if (m >= 1.41421356f) m = m * 0.5f, e = e + 1;
  const float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
  float s = 1.0f / 9.0f;
  s = s * t2 + 1.0f / 7.0f;
  s = s * t2 + 1.0f / 5.0f;
  s = s * t2 + 1.0f / 3.0f;
  s = s * t2 + 1.0f;
  return float(e) + (2.0f * 1.44269504088896341f) * (t * s);
}

// x^p for x in [0, 1], p >= 1: exactly 0 below 2^-126 (no denormals, no log of zero).
inline float pow01(float x, float p) { return x < 1.17549435e-38f ? 0.0f : exp2_neg(p * log2_pos(x)); }

// x^p for a whole p >= 1 by binary powering: the factors x^(2^k) of p's set bits, lowest
// first. Exact but for float rounding, and a few multiplications instead of pow01's log and
// exponential polynomials. The SIMD kernels' pow_int_v() multiplies in the same order.
inline float pow_int(float x, int p) {
  float r = 1.0f, b = x;
  for (;;) {
    if (p & 1) r = r * b;
    p >>= 1;
    if (!p) return r;
    b = b * b;
  }
}

// Below this |g|^2 a sample counts as having no gradient (ambient only, no NaN). g is the
// shading layout's gradient (whole numbers up to 127 or 32767 at the voxels, PreparedVolume::
// gradient_scale()) or the cell-gradient fallback's difference, both over the spacing. At
// ordinary spacings a voxel's non-zero gradient is far above it in both, so it catches zero
// and interpolations that cancel to within 1e-6, as the reference's |g| > 0.
inline constexpr float kMinGradient2 = 1e-12f;

// The lighting {D, S} of a sample with (unnormalised) gradient g, and with mag its magnitude
// |g| (0 below kMinGradient2; the interpolated segment lighting weights its ends by it). Scalar
// reference of the SIMD kernels' light_v(): the same operations in the same order.
inline void light_sample(const LightSetup& L, const float g[3], float& D, float& S, float* mag = nullptr) {
  const float g2 = (g[0] * g[0] + g[1] * g[1]) + g[2] * g[2];
  if (!(g2 > kMinGradient2)) {
    D = L.ka, S = 0;
    if (mag) *mag = 0;
    return;
  }
  const float inv = 1.0f / std::sqrt(g2);
  if (mag) *mag = g2 * inv;
  const float nl = std::abs(((g[0] * L.l[0] + g[1] * L.l[1]) + g[2] * L.l[2]) * inv);
  const float nh = std::min(std::abs(((g[0] * L.h[0] + g[1] * L.h[1]) + g[2] * L.h[2]) * inv), 1.0f);
  D = L.ka + L.kd * nl;
  S = L.ks * (L.p_int ? pow_int(nh, L.p_int) : pow01(nh, L.p));
}

// Gradient opacity's factor of a sample whose gradient magnitude is mag.
inline float gradient_opacity_factor(const LightSetup& L, float mag) {
  return std::clamp((mag - L.go_lo) * L.go_inv, 0.0f, 1.0f);
}

// The opacity of a segment of opacity alpha whose extinction is scaled by f in [0, 1]:
// 1 - (1 - alpha)^f (exactly 1 for an opaque segment with f > 0, 0 for f = 0).
inline float scale_alpha(float alpha, float f) {
  if (!(f > 0.0f)) return 0.0f;
  const float t = 1.0f - alpha;
  return t < 1.17549435e-38f ? 1.0f : 1.0f - exp2_neg(f * log2_pos(t));
}

}  // namespace tauview
