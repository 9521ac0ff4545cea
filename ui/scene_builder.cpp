#include "scene_builder.h"

#include <algorithm>

namespace tauview::ui {

BuiltScene build_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf,
                       const SceneParams& p, double step_factor) {
  const DataWindow w = p.window ? *p.window : default_window(volume->volume());
  SceneBuildTimes times;
  BuiltScene out;
  out.step_factor = std::max(step_factor, 1.0);
  out.base_step = p.step;
  // base x factor, as scene_at_factor() computes it: the same step to the bit.
  const double step = out.step_factor == 1 ? p.step : p.step * out.step_factor;
  out.scene = std::make_shared<Scene>(bake_scene(
      std::move(volume), tf, bake_params(p.method, step, p.threshold, w, p.table_size, p.shade), nullptr, &times));
  out.bake_us = times.bake_us;
  out.ess_us = times.ess_us;
  return out;
}

}  // namespace tauview::ui
