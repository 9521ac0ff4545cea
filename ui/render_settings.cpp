#include "render_settings.h"

#include <algorithm>
#include <cmath>

#include <unistd.h>

namespace tauview::ui {

bool early_termination(const EngineSettings& e) { return e.ert > 0; }

void set_early_termination(EngineSettings& e, bool on) { e.ert = on ? kErtOn : 0.0f; }

void set_sample_distance(SceneSettings& s, double step) { s.step = std::max(0.01, step); }

int threads_shown(const EngineSettings& e, int hardware_threads) {
  return e.threads > 0 ? e.threads : hardware_threads;
}

int resolution_percent(float resolution) { return int(std::lround(resolution * 100)); }

float resolution_from_percent(int percent) { return percent / 100.0f; }

const char* layout_mode_label(LayoutMode m) {
  switch (m) {
    case LayoutMode::automatic: return "auto";
    case LayoutMode::plain: return "plain";
    case LayoutMode::redundant: return "redundant";
  }
  return "?";
}

Layout choose_layout(LayoutMode mode, uint64_t plain_bytes, uint64_t redundant_bytes, uint64_t ram_bytes) {
  if (mode == LayoutMode::plain) return Layout::plain;
  if (mode == LayoutMode::redundant) return Layout::redundant;
  // Both stay in memory (the plain samples feed ESS and the histogram); a quarter of RAM leaves
  // room for the rest of the process and the machine.
  return plain_bytes + redundant_bytes < ram_bytes / 4 ? Layout::redundant : Layout::plain;
}

uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : 0;
}

void set_threshold_enabled(TfEditorModel& m, bool on) {
  const DataWindow w = m.window();
  m.set_threshold(on ? std::optional<double>(w.lo + 0.1 * (w.hi - w.lo)) : std::nullopt);
}

SceneParams scene_params_for(const Settings& s, const TfEditorModel& tf) {
  SceneParams p;
  static_cast<SceneSettings&>(p) = s.scene;
  p.threshold = tf.threshold();
  p.window = tf.window();
  p.shade = s.shading.on;
  return p;
}

RenderRequest make_render_request(std::shared_ptr<const Scene> scene, Method method,
                                  const RenderOptions& panel, RenderSize size, const Camera& camera,
                                  uint64_t tag) {
  RenderRequest r;
  r.scene = std::move(scene);
  r.camera = camera;
  r.options = panel;
  r.options.method = method;
  r.options.width = size.width, r.options.height = size.height;
  r.options.nominal = false;  // the viewer shows no nominal sample count
  r.tag = tag;
  return r;
}

}  // namespace tauview::ui
