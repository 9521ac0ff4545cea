#include "frame_governor.h"

#include <algorithm>
#include <cmath>

namespace tauview::ui {

void CostModel::add(double work, double ms) {
  if (!(work > 0) || !(ms >= 0) || !std::isfinite(ms)) return;
  sw_ = kDecay * sw_ + 1;
  sx_ = kDecay * sx_ + work;
  sy_ = kDecay * sy_ + ms;
  sxx_ = kDecay * sxx_ + work * work;
  sxy_ = kDecay * sxy_ + work * ms;
  ++frames_;
  const double mx = sx_ / sw_, my = sy_ / sw_;
  const double var = sxx_ / sw_ - mx * mx;
  // Only frame sizes that differ by kMinSpread (relative standard deviation) carry information
  // on the split between the parts: the hysteresis moves the size by a few per cent while the
  // cost per pixel follows the view (an orbit: +-15%), and a fit over such frames read the
  // view's change as a fixed part of 25-29 ms of a 30 ms frame (issue 10 (d)).
  if (var > kMinSpread * kMinSpread * mx * mx) {
    const double slope = (sxy_ / sw_ - mx * my) / var;
    const double icept = my - slope * mx;
    if (slope > 0 && icept >= 0) {
      // A fixed part above kMaxFixedShare of the frames' mean is noise too (a frame's fixed
      // work, its set-up and the threads' wake-up, is a millisecond or two): through the mean,
      // with the fixed part capped.
      fixed_ = std::min(icept, kMaxFixedShare * my);
      per_pixel_ = (my - fixed_) / mx;
      return;
    }
    // Noise made the fit unphysical (a negative part): fall through to the proportional one.
  }
  fixed_ = std::clamp(fixed_, 0.0, kMaxFixedShare * my);
  per_pixel_ = (my - fixed_) / mx;
}

double CostModel::work_for(double ms) const {
  if (!(per_pixel_ > 0)) return 0;
  return std::max(0.0, (ms - fixed_) / per_pixel_);
}

void FrameGovernor::scaled_size(int full_w, int full_h, double scale, int& w, int& h) {
  w = std::max(8, int(std::lround(full_w * scale)));
  h = std::max(8, int(std::lround(full_h * scale)));
}

GovernorChoice FrameGovernor::choose(int full_w, int full_h) const {
  if (!settings_.enabled) return {1, 1};
  if (!model_.ready()) return current_;
  const double budget = settings_.budget_ms();
  const double full_px = double(full_w) * double(full_h);
  const double floor = std::clamp(settings_.scale_floor, 0.05, 1.0);
  // The budget is for the display interval: the render gets what the measured overhead leaves.
  const double work = model_.work_for(kAim * budget - overhead_ms());
  GovernorChoice c;
  if (work >= full_px) return c;  // full quality fits the budget
  c.scale = std::sqrt(work / full_px);
  if (c.scale >= floor) return c;
  // At the floor: a larger sample distance, in quarter steps so that small changes of the fit do
  // not change it (the nearest: rounding up could leave the frame below the dead band for good).
  c.scale = floor;
  int w, h;
  scaled_size(full_w, full_h, floor, w, h);
  // frame_work(px, f) = work: f = (1 - share) / (work / px - share); unreachable when even an
  // endless step leaves more than the step-free share.
  const double per = work / (double(w) * double(h)) - kStepFreeShare;
  const double need = per > 0 ? (1 - kStepFreeShare) / per : settings_.max_step_factor;
  c.step_factor = std::clamp(std::round(need * 4.0) / 4.0, 1.0, std::max(1.0, settings_.max_step_factor));
  return c;
}

void FrameGovernor::begin_interaction(int full_w, int full_h) {
  interacting_ = true;
  if (!settings_.enabled) {
    current_ = {1, 1};
  } else if (!have_last_) {
    current_ = model_.ready() ? choose(full_w, full_h) : GovernorChoice{0.5, 1};
    have_last_ = true;
  }
}

GovernorChoice FrameGovernor::next(int full_w, int full_h) {
  if (!settings_.enabled) return current_ = {1, 1};
  if (!have_last_) begin_interaction(full_w, full_h);
  if (model_.ready()) {
    int w, h;
    scaled_size(full_w, full_h, current_.scale, w, h);
    // The predicted display interval: the render and what the loop adds to it.
    const double predicted =
        model_.predict(frame_work(double(w) * double(h), current_.step_factor)) + overhead_ms();
    const double budget = settings_.budget_ms();
    const bool at_top = current_.scale >= 1 && current_.step_factor <= 1;
    const bool at_bottom = current_.step_factor >= settings_.max_step_factor;
    const bool in_band = predicted >= kLow * budget && predicted <= kHigh * budget;
    // Inside the band, or already at the end the prediction pushes towards: keep.
    if (!(in_band || (at_top && predicted < kLow * budget) || (at_bottom && predicted > kHigh * budget)))
      current_ = choose(full_w, full_h);
  }
  return current_;
}

void FrameGovernor::report_overhead(double ms) {
  if (!(ms >= 0) || !std::isfinite(ms)) return;
  overhead_[overhead_n_ % kOverheadFrames] = ms;
  ++overhead_n_;
}

double FrameGovernor::overhead_ms() const {
  const int n = std::min(overhead_n_, kOverheadFrames);
  if (n == 0) return 0;
  double v[kOverheadFrames];
  std::copy(overhead_, overhead_ + n, v);
  std::nth_element(v, v + n / 2, v + n);
  return v[n / 2];
}

void FrameGovernor::report(double pixels, double step_factor, double ms) {
  model_.add(frame_work(pixels, step_factor), ms);
}

}  // namespace tauview::ui
