// The full-quality render size: the view's pixels times the resolution, never below 8 x 8.
#include <gtest/gtest.h>

#include "render_size.h"

using namespace tauview::ui;

TEST(RenderSize, TheViewsPixelsTimesTheResolution) {
  RenderSize s = render_size(395, 516, 1.0f);
  EXPECT_EQ(s.width, 395);
  EXPECT_EQ(s.height, 516);
  s = render_size(395, 516, 0.5f);  // the Resolution slider at 50 %
  EXPECT_EQ(s.width, 198);
  EXPECT_EQ(s.height, 258);
}

TEST(RenderSize, NeverBelowEightPixels) {
  RenderSize s = render_size(10, 3, 0.25f);
  EXPECT_EQ(s.width, 8);
  EXPECT_EQ(s.height, 8);
}
