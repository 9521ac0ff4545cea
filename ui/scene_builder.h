// Builds the immutable Scene snapshot the render thread reads, timing the two rebuilds every TF,
// threshold or sample-distance change costs: the table bake and the ESS classification (both in
// the renderer's bake_scene, the one bake + classify).
#pragma once

#include <memory>
#include <optional>

#include "render.h"
#include "settings.h"

namespace tauview::ui {

// What a scene snapshot is baked from, derived from the settings (settings.h; the viewer's by
// scene_params_for in render_settings.h): their scene part (method, d, threshold, window, table
// size) and whether the tables carry lighting (Settings::shading.on). Shaded tables add the
// moment table and, for preint-full, the back-weighted 2D table.
struct SceneParams : SceneSettings {
  bool shade = false;
};

struct BuiltScene {
  std::shared_ptr<const Scene> scene;
  // The scene's sample distance is step_factor x base_step (SceneParams::step): see
  // ViewState::scene_factor, which a view of it takes from these.
  double step_factor = 1;
  double base_step = 0;
  double bake_us = 0;  // bake_for: summed, point, colour-tau (and the 2D table for preint-full)
  double ess_us = 0;   // classify_macrocells
};

// Throws Error for parameters bake() rejects. step_factor > 1 bakes the tables at that multiple
// of p.step (a TF edit during a drag, at RenderLoop::step_factor_hint(): the governed frames'
// step), and the ESS map from them (the same map: it depends only on which values are visible).
BuiltScene build_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf,
                       const SceneParams& p, double step_factor = 1);

}  // namespace tauview::ui
