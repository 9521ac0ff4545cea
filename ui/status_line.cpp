#include "status_line.h"

#include <cstdio>

namespace tauview::ui {

std::string human_count(double n) {
  char buf[32];
  if (n >= 1e9)
    std::snprintf(buf, sizeof buf, "%.2f G", n / 1e9);
  else if (n >= 1e6)
    std::snprintf(buf, sizeof buf, "%.2f M", n / 1e6);
  else if (n >= 1e3)
    std::snprintf(buf, sizeof buf, "%.1f k", n / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.0f", n);
  return buf;
}

std::string format_status_line(const StatusFigures& f) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%.1f ms/frame  |  %.0f fps (UI %.0f fps, %.1f ms CPU)  |  %s samples  |  %d x %d  |  %s  |  %s  |  "
                "%s  |  table %d: %.0f us + ESS %.0f us",
                f.ms, f.ms > 0 ? 1000.0 / f.ms : 0.0, f.ui_fps, f.ui_ms,
                human_count(double(f.samples)).c_str(), f.width, f.height, method_name(f.method),
                isa_name(f.isa), layout_name(f.layout), f.table_size, f.bake_us, f.ess_us);
  return buf;
}

const std::string& StatusThrottle::update(const std::string& text, bool interactive, double now_s) {
  if (!any_ || !interactive || now_s - shown_t_ >= kStatusRefreshS) shown_ = text, shown_t_ = now_s, any_ = true;
  return shown_;
}

}  // namespace tauview::ui
