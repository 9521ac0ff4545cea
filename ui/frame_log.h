// `tauview --frame-log FILE.csv`: one CSV row per displayed frame, so a scripted interaction in a
// real window can be measured (the interaction bench writes the same figures without a window).
// Columns: t_ms (display time since the viewer started), input_t_ms (time of the newest input
// the frame reflects, empty if none), render_ms, scale (per axis, 1 = full), step (sample
// distance), pass (interactive, refine or final), cancelled (frames cancelled since the last row).
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace tauview::ui {

struct FrameLogRow {
  double t_ms = 0;
  std::optional<double> input_t_ms;
  double render_ms = 0;
  double scale = 1;
  double step = 0;
  const char* pass = "final";  // "interactive", "refine" or "final"
  uint64_t cancelled = 0;
};

inline constexpr const char* kFrameLogHeader = "t_ms,input_t_ms,render_ms,scale,step,pass,cancelled";
// One row without its newline; times to 0.001 ms, scale and step to 4 significant digits.
std::string format_frame_log_row(const FrameLogRow& r);

class FrameLog {
 public:
  FrameLog() = default;
  ~FrameLog();
  FrameLog(const FrameLog&) = delete;
  FrameLog& operator=(const FrameLog&) = delete;
  // Creates the file and writes the header. Throws Error naming the file when it cannot.
  void open(const std::string& path);
  bool is_open() const { return file_ != nullptr; }
  // Appends a row and flushes it (a viewer killed by a script keeps its rows).
  void write(const FrameLogRow& r);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace tauview::ui
