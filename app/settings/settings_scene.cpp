// The settings' scene: the bake parameters and the baked scene they give. Kept apart from
// settings.cpp (camera and render options, no tables) so that the session fuzz target links the
// settings' meaning without the renderer's bake (scripts/fuzz.sh).
#include "settings.h"

namespace tauview {

BakeParams bake_params_for(const Settings& s, const Volume& v) {
  const SceneSettings& sc = s.scene;
  return bake_params(sc.method, sc.step, sc.threshold, sc.window ? *sc.window : default_window(v), sc.table_size,
                     s.shading.on);
}

Scene make_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf, const Settings& s) {
  const BakeParams p = bake_params_for(s, volume->volume());
  return bake_scene(std::move(volume), tf, p);
}

}  // namespace tauview
