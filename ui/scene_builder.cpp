#include "scene_builder.h"

namespace tauview::ui {

BuiltScene build_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf,
                       const SceneParams& p) {
  const DataWindow w = p.window ? *p.window : default_window(volume->volume());
  SceneBuildTimes times;
  BuiltScene out;
  out.scene = std::make_shared<Scene>(bake_scene(
      std::move(volume), tf, bake_params(p.method, p.step, p.threshold, w, p.table_size, p.shade), nullptr, &times));
  out.bake_us = times.bake_us;
  out.ess_us = times.ess_us;
  return out;
}

}  // namespace tauview::ui
