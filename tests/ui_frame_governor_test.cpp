// The frame-time governor against a fake renderer whose time is fixed + per pixel (no clock:
// the test computes each frame's time and reports it), docs/viewer.md "What adapts".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "frame_governor.h"

using namespace tauview::ui;

namespace {

// A frame of w x h pixels at step factor f costs fixed + per_px * w * h * (share + (1 - share)
// / f): `share` of a pixel's cost does not shrink with the step, as in the real renderer (ray
// set-up and the ESS walk: 0.37 measured on bonsai, frame_governor.h).
struct FakeRenderer {
  double fixed_ms, per_px_ms;
  double step_free = kStepFreeShare;
  double ms(const GovernorChoice& c, int full_w, int full_h) const {
    int w, h;
    FrameGovernor::scaled_size(full_w, full_h, c.scale, w, h);
    return fixed_ms + per_px_ms * double(w) * double(h) * (step_free + (1 - step_free) / c.step_factor);
  }
};

// Runs n governed frames; returns their times. With overhead_ms, each frame's display interval
// also has that much outside the render (reported as the loop does), and the times returned are
// the intervals.
std::vector<double> run(FrameGovernor& g, const FakeRenderer& r, int n, int w = 875, int h = 756,
                        std::vector<GovernorChoice>* choices = nullptr, double overhead_ms = 0) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    const GovernorChoice c = g.next(w, h);
    if (choices) choices->push_back(c);
    const double ms = r.ms(c, w, h);
    int sw, sh;
    FrameGovernor::scaled_size(w, h, c.scale, sw, sh);
    g.report(double(sw) * sh, c.step_factor, ms);
    if (overhead_ms > 0) g.report_overhead(overhead_ms);
    t.push_back(ms + overhead_ms);
  }
  return t;
}

}  // namespace

TEST(CostModel, FitsFixedPlusPerPixelExactly) {
  CostModel m;
  m.add(1000, 3 + 0.01 * 1000);
  m.add(4000, 3 + 0.01 * 4000);
  EXPECT_NEAR(m.fixed_ms(), 3.0, 1e-9);
  EXPECT_NEAR(m.per_pixel_ms(), 0.01, 1e-12);
  EXPECT_NEAR(m.work_for(23), 2000, 1e-6);
  EXPECT_EQ(CostModel().work_for(10), 0);  // no model: no work
}

TEST(FrameGovernor, SettlesWithinFifteenPercentOfTheBudgetInFiveFrames) {
  // bonsai-like: 256 ms for the full 875x756 image, 2 ms fixed; and a cheap, fixed-heavy case.
  for (const FakeRenderer r : {FakeRenderer{2, 254.0 / (875 * 756)}, FakeRenderer{8, 60.0 / (875 * 756)}}) {
    FrameGovernor g;
    g.begin_interaction(875, 756);
    const std::vector<double> t = run(g, r, 12);
    const double budget = g.settings().budget_ms();
    for (size_t i = 4; i < t.size(); ++i) EXPECT_NEAR(t[i], budget, 0.15 * budget) << "frame " << i;
  }
}

TEST(FrameGovernor, DoesNotOscillateUnderNoise) {
  // +-5% alternating noise on every frame: once settled, the scale stays put.
  FrameGovernor g;
  g.begin_interaction(875, 756);
  const FakeRenderer r{2, 254.0 / (875 * 756)};
  std::vector<double> scales;
  for (int i = 0; i < 40; ++i) {
    const GovernorChoice c = g.next(875, 756);
    int w, h;
    FrameGovernor::scaled_size(875, 756, c.scale, w, h);
    g.report(double(w) * h, c.step_factor, r.ms(c, 875, 756) * (i % 2 ? 1.05 : 0.95));
    scales.push_back(c.scale);
  }
  int changes = 0;
  for (size_t i = 6; i < scales.size(); ++i) changes += scales[i] != scales[i - 1];
  EXPECT_EQ(changes, 0);
}

TEST(FrameGovernor, StartsFromTheScaleTheLastInteractionEndedWith) {
  FrameGovernor g;
  const FakeRenderer r{2, 254.0 / (875 * 756)};
  g.begin_interaction(875, 756);
  run(g, r, 8);
  const double ended = g.current().scale;
  EXPECT_LT(ended, 0.5);
  g.end_interaction();
  // Refinement renders (full-size pieces) feed the model in between; the scale stays.
  g.report(875.0 * 756 / 16, 1, r.fixed_ms + r.per_px_ms * 875 * 756 / 16);
  g.begin_interaction(875, 756);
  EXPECT_EQ(g.current().scale, ended);
  EXPECT_EQ(g.next(875, 756).scale, ended);
}

TEST(FrameGovernor, StepGrowsOnlyAtTheFloor) {
  // Expensive enough that even the floor misses the budget (500 ms for the full image, 45 ms at
  // scale 0.3), not so much that 4x the step misses it too.
  const FakeRenderer r{1, 500.0 / (875 * 756)};
  FrameGovernor g;
  g.begin_interaction(875, 756);
  std::vector<GovernorChoice> cs;
  const std::vector<double> t = run(g, r, 10, 875, 756, &cs);
  for (const GovernorChoice& c : cs) {
    if (c.step_factor > 1) {
      EXPECT_EQ(c.scale, g.settings().scale_floor);
    }
  }
  EXPECT_EQ(cs.back().scale, g.settings().scale_floor);
  EXPECT_GT(cs.back().step_factor, 1);
  EXPECT_LE(t.back(), g.settings().budget_ms());
  // Cheap: full scale, never a larger step.
  FrameGovernor cheap;
  cheap.begin_interaction(875, 756);
  cs.clear();
  run(cheap, FakeRenderer{1, 10.0 / (875 * 756)}, 10, 875, 756, &cs);
  for (const GovernorChoice& c : cs) EXPECT_EQ(c.step_factor, 1);
  EXPECT_EQ(cs.back().scale, 1);
}

TEST(FrameGovernor, TargetFpsAndOffSwitch) {
  const FakeRenderer r{2, 254.0 / (875 * 756)};
  for (double fps : {15.0, 60.0}) {
    GovernorSettings s;
    s.target_fps = fps;
    FrameGovernor g(s);
    g.begin_interaction(875, 756);
    const std::vector<double> t = run(g, r, 8);
    EXPECT_NEAR(t.back(), 1000 / fps, 0.15 * 1000 / fps) << fps;
  }
  GovernorSettings off;
  off.enabled = false;
  FrameGovernor g(off);
  g.begin_interaction(875, 756);
  std::vector<GovernorChoice> cs;
  run(g, r, 4, 875, 756, &cs);
  for (const GovernorChoice& c : cs) {
    EXPECT_EQ(c.scale, 1);
    EXPECT_EQ(c.step_factor, 1);
  }
}

TEST(FrameGovernor, FramesAtTheFloorSettleWhateverTheStepSaves) {
  // At the floor the step does the rest; the step-free share of the real renderer is not known
  // exactly (0.37 measured on bonsai, the model assumes 0.4): from none to 0.6, the frames
  // settle within 15% of the budget by the eighth frame (the fit learns the mismatch). (With work = pixels / step, the model of before, a share of
  // 0.4 left every floor frame 1.5-2x over its budget: issue 10's 130 ms frames.)
  for (double share : {0.0, 0.25, 0.4, 0.6}) {
    const FakeRenderer r{1, 400.0 / (875 * 756), share};
    FrameGovernor g;
    g.begin_interaction(875, 756);
    std::vector<GovernorChoice> cs;
    const std::vector<double> t = run(g, r, 12, 875, 756, &cs);
    const double budget = g.settings().budget_ms();
    EXPECT_EQ(cs.back().scale, g.settings().scale_floor) << share;
    EXPECT_GT(cs.back().step_factor, 1) << share;
    for (size_t i = 7; i < t.size(); ++i) EXPECT_NEAR(t[i], budget, 0.15 * budget) << "share " << share << " frame " << i;
  }
}

TEST(FrameGovernor, BudgetsTheDisplayIntervalNotOnlyTheRender) {
  // 10 ms of every interval lie outside the render (conversion, publishing, scheduling): the
  // interval, not the render, settles within 15% of the budget in 5 frames, and its median stays
  // within the budget. (A governor that fits only the render gives it 91% of the budget: 30 ms
  // renders, 40 ms intervals, 25 fps.)
  for (const FakeRenderer r : {FakeRenderer{2, 254.0 / (875 * 756)}, FakeRenderer{8, 60.0 / (875 * 756)}}) {
    FrameGovernor g;
    g.begin_interaction(875, 756);
    std::vector<double> t = run(g, r, 12, 875, 756, nullptr, 10);
    const double budget = g.settings().budget_ms();
    for (size_t i = 4; i < t.size(); ++i) EXPECT_NEAR(t[i], budget, 0.15 * budget) << "frame " << i;
    std::sort(t.begin() + 4, t.end());
    EXPECT_LE(t[4 + (t.size() - 4) / 2], budget);
    EXPECT_NEAR(g.overhead_ms(), 10, 1e-9);
  }
}

TEST(FrameGovernor, OneSlowIntervalDoesNotShrinkTheFrames) {
  // The overhead is the median of the last frames: one frame descheduled for 200 ms moves
  // nothing, a lasting change does.
  FrameGovernor g;
  for (int i = 0; i < 8; ++i) g.report_overhead(2);
  g.report_overhead(200);
  EXPECT_EQ(g.overhead_ms(), 2);
  for (int i = 0; i < 5; ++i) g.report_overhead(6);
  EXPECT_EQ(g.overhead_ms(), 6);
  g.report_overhead(-1), g.report_overhead(NAN);  // ignored
  EXPECT_EQ(g.overhead_ms(), 6);
}

TEST(FrameGovernor, AViewDependentCostDoesNotDropTheScaleToTheFloor) {
  // An orbit: the cost per pixel follows the view (+-15% over 40 frames) with +-4% noise on top,
  // as bonsai with its TF does while it turns, 1 ms fixed, 52 ms for the full image, 3 ms of
  // every interval outside the render. The budget is met near scale 0.72. The scale changes by
  // a few per cent at a time (hysteresis), so the frame sizes barely differ while the cost moves
  // with the view: a least-squares split of such frames into fixed + per pixel can read the
  // view's change as a large fixed part, and a governor that trusts it answers a small overshoot
  // with a frame at the floor (issue 10 (d): 0.30 at one frame of the bonsai orbit).
  const int W = 875, H = 756;
  const double fixed = 1, per_px = 51.0 / (W * H), overhead = 3;
  FrameGovernor g;
  g.begin_interaction(W, H);
  uint32_t rng = 12345;
  double lowest = 1;
  for (int i = 0; i < 400; ++i) {
    const GovernorChoice c = g.next(W, H);
    if (i >= 5) lowest = std::min(lowest, c.scale);
    int w, h;
    FrameGovernor::scaled_size(W, H, c.scale, w, h);
    rng = rng * 1664525u + 1013904223u;
    const double noise = 1 + 0.04 * (double(rng >> 8) / double(1u << 24) * 2 - 1);
    const double view = 1 + 0.15 * std::sin(2 * std::acos(-1.0) * i / 40.0);
    g.report(double(w) * h, c.step_factor, (fixed + per_px * w * h * view) * noise);
    g.report_overhead(overhead);
  }
  EXPECT_GE(lowest, 0.55);
}
