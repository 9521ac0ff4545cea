// The viewer's status line, formatted from plain figures so tests can read it without a window:
// what the frame on screen cost and how it was made.
#pragma once

#include <cstdint>
#include <string>

#include "render.h"

namespace tauview::ui {

struct StatusFigures {
  double ms = 0;      // render time of the frame on screen
  double ui_fps = 0;  // frames the UI draws per second
  double ui_ms = 0;   // the UI thread's CPU ms per drawn frame (ImGui, upload, GL draw under llvmpipe)
  uint64_t samples = 0;
  int width = 0, height = 0;
  Method method = Method::preint;
  Isa isa = Isa::scalar;
  int table_size = 256;
  double bake_us = 0, ess_us = 0;  // the table rebuild and the ESS classification
  Layout layout = Layout::plain;   // the voxel layout the frame was rendered from
};

// "12.5 ms/frame  |  80 fps (UI 60 fps, 4.2 ms CPU)  |  1.23 M samples  |  640 x 480  |  preint  |
// avx2  |  redundant  |  table 256: 35 us + ESS 120 us" (on one line). fps is 1000 / ms (0 when
// ms is 0).
std::string format_status_line(const StatusFigures& f);

// The status line's text while governed frames come in (30 a second during a drag) is refreshed
// at most every kStatusRefreshS: figures changing 30 times a second cannot be read, and each
// change redrew the status strip (0.3-0.9 ms of llvmpipe per frame, docs/viewer.md). Any other
// frame's figures (a refinement, the final image) show at once.
inline constexpr double kStatusRefreshS = 0.25;
class StatusThrottle {
 public:
  // The text to show at now_s (seconds, any steady clock) for a frame whose figures are `text`.
  const std::string& update(const std::string& text, bool interactive, double now_s);

 private:
  std::string shown_;
  double shown_t_ = 0;
  bool any_ = false;
};

// 1234 -> "1.2 k", 1.5e6 -> "1.50 M", 2e9 -> "2.00 G"; below 1000 the integer.
std::string human_count(double n);

}  // namespace tauview::ui
