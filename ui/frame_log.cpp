#include "frame_log.h"

#include "error.h"

namespace tauview::ui {

std::string format_frame_log_row(const FrameLogRow& r) {
  char input[32] = "";
  if (r.input_t_ms) std::snprintf(input, sizeof input, "%.3f", *r.input_t_ms);
  char row[192];
  std::snprintf(row, sizeof row, "%.3f,%s,%.3f,%.4g,%.4g,%s,%llu", r.t_ms, input, r.render_ms, r.scale, r.step, r.pass,
                static_cast<unsigned long long>(r.cancelled));
  return row;
}

FrameLog::~FrameLog() {
  if (file_) std::fclose(file_);
}

void FrameLog::open(const std::string& path) {
  if (file_) std::fclose(file_);
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw Error(path + ": cannot write the frame log");
  std::fprintf(file_, "%s\n", kFrameLogHeader);
  std::fflush(file_);
}

void FrameLog::write(const FrameLogRow& r) {
  if (!file_) return;
  std::fprintf(file_, "%s\n", format_frame_log_row(r).c_str());
  std::fflush(file_);
}

}  // namespace tauview::ui
