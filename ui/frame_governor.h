// The frame-time governor of the interactive render loop (render_loop.h): while the user
// interacts, it picks the render scale (per axis) and, only once the scale sits at its floor, a
// larger sample distance, so that a frame costs about the budget (1000 / target fps ms).
//
// The cost model is fitted to the measured render times: ms = fixed + per_pixel * work, work =
// pixels x (kStepFreeShare + (1 - kStepFreeShare) / step_factor), by a weighted least-squares
// fit whose old frames decay (volumes, TFs and the machine's load change as the user works).
// Over frames of nearly one size (under 10% apart) the fixed part keeps its last estimate, and
// it never exceeds half the frames' mean time: the cost per pixel changes with the view, and a
// fit that reads that change as a fixed part answers a small overshoot with a drastic cut.
//
// Why not work = pixels / step_factor: a larger sample distance takes proportionally fewer
// samples, but a ray's set-up, its walk through ESS's empty space and its packet's iteration
// count do not shrink with it. Measured on bonsai (default TF, 263x227, the floor at 875x756):
// 4x the step cost 0.53 of 1x (CPU time), not 0.25, so the old model expected a frame at the
// floor to cost a quarter of what it did, and the governor settled over its budget there.
//
// Why hysteresis: a scale chosen from a noisy fit would change every frame, and the image would
// shimmer. The governor keeps its scale while the predicted time stays inside a dead band
// ([kLow, kHigh] x budget) and otherwise aims at kAim x budget. The band sits below the budget
// so that the median interval meets the target fps despite the noise of the fit.
//
// What the user sees is the display interval, not the render: the loop measures what each
// interval has outside the render (the 8-bit copy, publishing, its own work, being descheduled)
// and reports it (report_overhead); the governor budgets render + that overhead.
//
// Plain code without clocks or threads: the caller measures and reports.
#pragma once

#include <cstdint>

namespace tauview::ui {

struct GovernorSettings {
  bool enabled = true;        // off: every frame at full quality (scale 1, step factor 1)
  double target_fps = 30;     // the View menu offers 15, 30 and 60
  double scale_floor = 0.3;   // per axis; below it the sample distance grows instead
  double max_step_factor = 4; // the largest sample distance, in multiples of the scene's
  double budget_ms() const { return 1000.0 / target_fps; }
};

// The share of a pixel's cost that a larger sample distance does not reduce (above).
inline constexpr double kStepFreeShare = 0.4;
// The work of a frame of `pixels` at step_factor, in pixels at step factor 1.
inline double frame_work(double pixels, double step_factor) {
  const double f = step_factor > 1 ? step_factor : 1;
  return pixels * (kStepFreeShare + (1 - kStepFreeShare) / f);
}

// ms = fixed + per_pixel * work (work: frame_work(), or plain pixels): an exponentially weighted
// least-squares fit (each new frame weighs 1, older ones decay by kDecay per frame).
class CostModel {
 public:
  static constexpr double kDecay = 0.8;
  // The fit splits fixed from per-pixel cost only over frames whose sizes spread by this much
  // (relative standard deviation), and keeps the fixed part under this share of their mean
  // time; otherwise the fixed part keeps its last estimate (frame_governor.cpp).
  static constexpr double kMinSpread = 0.1, kMaxFixedShare = 0.5;
  void add(double work, double ms);
  double predict(double work) const { return fixed_ + per_pixel_ * work; }
  // The work that costs `ms` (0 when even the fixed part exceeds it).
  double work_for(double ms) const;
  bool ready() const { return frames_ > 0; }
  double fixed_ms() const { return fixed_; }
  double per_pixel_ms() const { return per_pixel_; }
  void reset() { *this = CostModel(); }

 private:
  double sw_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, sxy_ = 0;
  double fixed_ = 0, per_pixel_ = 0;
  uint64_t frames_ = 0;
};

struct GovernorChoice {
  double scale = 1;        // per axis, in (0, 1]; 1 = the full-quality image size
  double step_factor = 1;  // the sample distance in multiples of the scene's (>= 1)
};

class FrameGovernor {
 public:
  // The dead band and the aim, as fractions of the budget.
  static constexpr double kLow = 0.85, kHigh = 0.97, kAim = 0.91;

  explicit FrameGovernor(GovernorSettings s = {}) : settings_(s) {}
  void set_settings(const GovernorSettings& s) { settings_ = s; }
  const GovernorSettings& settings() const { return settings_; }

  // An interaction starts: frames continue from the scale and step the last interaction ended
  // with (the first interaction starts from the cost model, or at half scale without one).
  void begin_interaction(int full_w, int full_h);
  // The size and step of the next interactive frame for a full-quality image of full_w x full_h.
  GovernorChoice next(int full_w, int full_h);
  // A measured render (interactive frames and refinement chunks alike feed the model).
  void report(double pixels, double step_factor, double ms);
  // A governed frame's display interval outside its render (converting and publishing it, the
  // loop's own work, the scheduler): the budget is for the interval, so the render gets the
  // budget less this (the median of the last kOverheadFrames: one descheduled frame must not
  // shrink the next ones).
  void report_overhead(double ms);
  double overhead_ms() const;
  void end_interaction() { interacting_ = false; }
  bool interacting() const { return interacting_; }
  const CostModel& model() const { return model_; }
  GovernorChoice current() const { return current_; }

  // The render size of a scale (at least 8 x 8, the renderer's tiles).
  static void scaled_size(int full_w, int full_h, double scale, int& w, int& h);

 private:
  GovernorChoice choose(int full_w, int full_h) const;

  static constexpr int kOverheadFrames = 9;
  GovernorSettings settings_;
  CostModel model_;
  double overhead_[kOverheadFrames] = {};
  int overhead_n_ = 0;  // reported so far (the ring holds the last kOverheadFrames)
  GovernorChoice current_;
  bool have_last_ = false, interacting_ = false;
};

}  // namespace tauview::ui
