// alpha = 1 - exp(-x) approximations (paper section 2.2, eq. 4).
//
// For 0 <= x < 1: the minimum of the paper's four lines (Figure 1). Its error is at most
// 0.002583 on [0, 0.993] and grows to 0.00303 at x = 1 (see alpha_test.cpp).
// For x >= 1: our own four-line fit of the 0 <= x < inf case (three shifted tangents and a
// constant), max error 0.00682, a third of the paper's 0.022593 for its [0, inf) variant.
// The result is clamped to [0, 1].
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace tauview {

struct AlphaLine {
  float m, b;
};

inline constexpr AlphaLine kPaperLines[4] = {
    {0.92899820f, 0.000000000000f},
    {0.74334370f, 0.033600471330f},
    {0.57834930f, 0.102377274432f},
    {0.43401500f, 0.201140525933f},
};

inline constexpr AlphaLine kTailLines[4] = {
    {0.27314597f, 0.36555530f},
    {0.12691831f, 0.60427160f},
    {0.03646363f, 0.83596542f},
    {0.00000000f, 0.99317616f},
};

// The scalar reference of the vector kernels: the same operations in the same order.
inline float alpha_four_lines(float x) {
  const AlphaLine* l = x < 1.0f ? kPaperLines : kTailLines;
  float a0 = l[0].m * x + l[0].b;
  float a1 = l[1].m * x + l[1].b;
  float a2 = l[2].m * x + l[2].b;
  float a3 = l[3].m * x + l[3].b;
  float a = std::min(std::min(a0, a1), std::min(a2, a3));
  return std::clamp(a, 0.0f, 1.0f);
}

// e^r for |r| <= ln(2)/2 by its degree-6 Taylor polynomial in Horner's order (one_minus_exp_neg,
// lighting.h exp2_neg; the SIMD kernels' exp_poly6_v() multiplies in the same order).
inline float exp_poly6(float r) {
  float p = 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  return p * r + 1.0f;
}

// 1 - exp(-x) for x >= 0, absolute error below 1e-6 (the kernels' alpha where the exact
// exponential is wanted: preint-exact, and every method's partial last segment): Cody-Waite
// reduction by ln 2 and a degree-6 Taylor polynomial on |r| <= ln(2)/2; exactly 0 at x = 0.
// The SIMD kernels' one_minus_exp_neg_v() performs these float operations in this order, so
// scalar and vector agree bit for bit (std::expm1 is no vector instruction).
inline float one_minus_exp_neg(float x) {
  const float y = std::max(0.0f - x, -87.0f);
  const float n = std::nearbyint(y * 1.44269504088896341f);
  const float r = (y - n * 0.693359375f) - n * -2.12194440e-4f;
  const float p = exp_poly6(r);
  const uint32_t bits = uint32_t(int32_t(n) + 127) << 23;
  float two_n;
  std::memcpy(&two_n, &bits, sizeof two_n);
  return 1.0f - p * two_n;
}

}  // namespace tauview
