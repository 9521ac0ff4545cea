// Builds the immutable Scene snapshot the render thread reads, timing the two rebuilds every TF,
// threshold or sample-distance change costs: the table bake and the ESS classification (both in
// the renderer's bake_scene, the one bake + classify).
#pragma once

#include <memory>
#include <optional>

#include "render.h"

namespace tauview::ui {

struct SceneParams {
  Method method = Method::preint_full;  // as `render` (app/cli.h)
  double step = 0.5;
  std::optional<double> threshold;
  std::optional<DataWindow> window;
  int table_size = 256;
  // Gradient lighting (RenderOptions::shading.on): the tables then carry the moment table and,
  // for preint-full, the back-weighted 2D table, which shaded pre-integrated frames need.
  bool shade = false;
};

struct BuiltScene {
  std::shared_ptr<const Scene> scene;
  double bake_us = 0;  // bake_for: summed, point, colour-tau (and the 2D table for preint-full)
  double ess_us = 0;   // classify_macrocells
};

// Throws Error for parameters bake() rejects.
BuiltScene build_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf,
                       const SceneParams& p);

}  // namespace tauview::ui
