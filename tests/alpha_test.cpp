// The four-line approximation of 1 - exp(-x) (paper section 2.2, Figure 1), our tail fit, and
// the polynomial 1 - exp(-x) of the exact-alpha paths.
#include "alpha.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tauview {
namespace {

double max_error(double lo, double hi, int n, double* at = nullptr) {
  double worst = 0;
  for (int i = 0; i <= n; ++i) {
    double x = lo + (hi - lo) * i / n;
    double e = std::abs(double(alpha_four_lines(float(x))) - (1 - std::exp(-x)));
    if (e > worst) {
      worst = e;
      if (at) *at = x;
    }
  }
  return worst;
}

TEST(Alpha, PaperLinesStayWithinTheirStatedErrorOnZeroTo0993) {
  double e = max_error(0, 0.993, 200000);
  std::printf("four-line max error on [0, 0.993]: %.6f\n", e);
  EXPECT_LE(e, 0.002583 + 2e-6);
}

TEST(Alpha, PaperLinesReach0_00303AtOne) {
  // Just below 1 the paper's lines are still in use; their error there is 0.00303.
  double x = std::nextafter(1.0f, 0.0f);
  double e = std::abs(double(alpha_four_lines(float(x))) - (1 - std::exp(-x)));
  EXPECT_NEAR(e, 0.00303, 0.00002);
  double worst = max_error(0, std::nextafter(1.0f, 0.0f), 100000);
  EXPECT_LE(worst, 0.00304);
}

TEST(Alpha, TailFitBeatsThePapersInfiniteRangeBound) {
  double at = 0;
  double e = max_error(1, 200, 400000, &at);
  std::printf("tail max error on [1, 200]: %.6f at x = %.3f\n", e, at);
  EXPECT_LE(e, 0.022593);  // the paper's [0, inf) figure
  EXPECT_LE(e, 0.0069);    // what our fit achieves
  EXPECT_LE(max_error(0, 1e6, 100000), 0.022593);
}

TEST(Alpha, ClampedAndMonotone) {
  EXPECT_EQ(alpha_four_lines(0.0f), 0.0f);
  EXPECT_LE(alpha_four_lines(1e30f), 1.0f);
  EXPECT_GE(alpha_four_lines(1e30f), 0.99f);
  float prev = 0;
  for (int i = 0; i <= 100000; ++i) {
    float a = alpha_four_lines(float(i) * 1e-4f);
    EXPECT_GE(a, prev) << "x = " << i * 1e-4;
    prev = a;
  }
}

TEST(Alpha, PolynomialExpIsWithin1e6OfTheExactValueAndZeroAtZero) {
  EXPECT_EQ(one_minus_exp_neg(0.0f), 0.0f);
  double worst = 0;
  for (int i = 0; i <= 400000; ++i) {
    const float x = float(i) * 1e-4f;  // [0, 40]
    worst = std::max(worst, std::abs(double(one_minus_exp_neg(x)) + std::expm1(-double(x))));
  }
  std::printf("polynomial 1 - exp(-x) max error on [0, 40]: %.3g\n", worst);
  EXPECT_LT(worst, 1e-6);
  // Far out it saturates at 1 (the reduction clamps at 87) and never leaves [0, 1].
  for (float x : {50.0f, 87.0f, 100.0f, 1e6f, 1e30f}) {
    EXPECT_LE(one_minus_exp_neg(x), 1.0f) << x;
    EXPECT_GT(one_minus_exp_neg(x), 1.0f - 1e-6f) << x;
  }
  // Monotone on a fine grid near zero, where the ray-segment opacities live.
  float prev = 0;
  for (int i = 1; i <= 10000; ++i) {
    const float a = one_minus_exp_neg(float(i) * 1e-5f);
    EXPECT_GE(a, prev) << i;
    prev = a;
  }
}

}  // namespace
}  // namespace tauview
