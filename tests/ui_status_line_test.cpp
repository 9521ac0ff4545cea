// The viewer's status line for given figures: every field in its place (ms per frame, fps from
// it, the UI's fps and its cost per frame, samples in human units, image size, method, ISA, voxel layout, table size and the rebuild
// times in microseconds).
#include <gtest/gtest.h>

#include "status_line.h"

using namespace tauview;
using namespace tauview::ui;

TEST(StatusLine, FormatsEveryFigure) {
  StatusFigures f;
  f.ms = 12.5;
  f.ui_fps = 59.6;
  f.ui_ms = 4.25;
  f.layout = Layout::redundant;
  f.samples = 1234567;
  f.width = 640, f.height = 480;
  f.method = Method::preint_exact;
  f.isa = Isa::avx2;
  f.table_size = 1024;
  f.bake_us = 35.4, f.ess_us = 120.6;
  EXPECT_EQ(format_status_line(f),
            "12.5 ms/frame  |  80 fps (UI 60 fps, 4.2 ms CPU)  |  1.23 M samples  |  640 x 480  |  "
            "preint-exact  |  avx2  |  redundant  |  table 1024: 35 us + ESS 121 us");
}

TEST(StatusLine, ZeroMsGivesZeroFpsNotInfinity) {
  StatusFigures f;
  f.samples = 999;
  f.width = 8, f.height = 16;
  f.method = Method::standard;
  f.isa = Isa::scalar;
  EXPECT_EQ(format_status_line(f),
            "0.0 ms/frame  |  0 fps (UI 0 fps, 0.0 ms CPU)  |  999 samples  |  8 x 16  |  standard  |  scalar  |  "
            "plain  |  table 256: 0 us + ESS 0 us");
}

TEST(StatusLine, HumanCounts) {
  EXPECT_EQ(human_count(0), "0");
  EXPECT_EQ(human_count(999), "999");
  EXPECT_EQ(human_count(1234), "1.2 k");
  EXPECT_EQ(human_count(1.5e6), "1.50 M");
  EXPECT_EQ(human_count(2e9), "2.00 G");
}

TEST(StatusLine, GovernedFramesRefreshTheTextAtMostEveryQuarterSecond) {
  StatusThrottle t;
  EXPECT_EQ(t.update("a", true, 10.0), "a") << "the first text shows at once";
  EXPECT_EQ(t.update("b", true, 10.1), "a");
  EXPECT_EQ(t.update("c", true, 10.0 + kStatusRefreshS - 0.01), "a");
  EXPECT_EQ(t.update("d", true, 10.0 + kStatusRefreshS), "d");
  EXPECT_EQ(t.update("e", true, 10.3), "d");
  EXPECT_EQ(t.update("final", false, 10.31), "final") << "a refinement or final frame shows at once";
  EXPECT_EQ(t.update("f", true, 10.32), "final");
  EXPECT_EQ(t.update("g", false, 10.33), "g");
}
