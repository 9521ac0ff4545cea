#include "scene_builder.h"

#include <chrono>

namespace tauview::ui {

BuiltScene build_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf,
                       const SceneParams& p) {
  using clock = std::chrono::steady_clock;
  BakeParams bp;
  bp.size = p.table_size;
  bp.step = p.step;
  bp.threshold = p.threshold;
  bp.window = p.window ? *p.window : default_window(volume->volume());
  bp.full_table = p.method == Method::preint_full;
  bp.moments = p.shade;
  bp.full_back_table = p.shade && p.method == Method::preint_full;
  auto t0 = clock::now();
  auto tables = std::make_shared<BakedTables>(bake_for(tf, bp, volume->volume()));
  auto t1 = clock::now();
  auto ess = std::make_shared<EmptySpaceMap>(classify_macrocells(*volume, *tables));
  auto t2 = clock::now();
  auto scene = std::make_shared<Scene>();
  scene->volume = std::move(volume);
  scene->tables = std::move(tables);
  scene->ess = std::move(ess);
  scene->tf = tf;
  scene->threshold = p.threshold;
  BuiltScene out;
  out.scene = std::move(scene);
  out.bake_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  out.ess_us = std::chrono::duration<double, std::micro>(t2 - t1).count();
  return out;
}

}  // namespace tauview::ui
