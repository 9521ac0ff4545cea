// The editor's TF presets: each one is a valid TF over any data window, choosing one replaces
// the editor's TF (one undo step), and each renders differently from the one before it. The
// Slicer CT presets hold Slicer's points in HU (signed and unsigned CT), and the CT presets
// carry Slicer's lighting: choosing one turns shading on with its coefficients, in the model
// and in the viewer's controller.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <thread>
#include <set>
#include <string>

#include "scene_builder.h"
#include "test_util.h"
#include "tf_editor_model.h"
#include "tf_presets.h"
#include "viewer_controller.h"
#include "volume_loader.h"

using namespace tauview;
using namespace tauview::ui;

namespace {

using test::spheres;

int preset_count() {
  int count = 0;
  tf_preset_names(count);
  return count;
}

int preset_index(const std::string& name) {
  int count = 0;
  const char* const* names = tf_preset_names(count);
  for (int i = 0; i < count; ++i)
    if (name == names[i]) return i;
  ADD_FAILURE() << "no preset " << name;
  return 0;
}

bool is_slicer(int index) {
  int count = 0;
  return std::string(tf_preset_names(count)[index]).find("(Slicer)") != std::string::npos;
}

Frame render_with(const TransferFunction& tf) {
  const Volume& v = spheres()->volume();
  BuiltScene b = build_scene(spheres(), tf, {});
  RenderOptions o;
  o.width = o.height = 48;
  o.threads = 2;
  o.isa = Isa::scalar;
  Frame f;
  render_frame(*b.scene, orbit_camera({}, v.bounding_radius()), o, f);
  return f;
}

}  // namespace

TEST(TfPresets, NamesAreDistinctAndEveryPresetIsValid) {
  int count = 0;
  const char* const* names = tf_preset_names(count);
  ASSERT_GE(count, 5);
  std::set<std::string> seen;
  for (int i = 0; i < count; ++i) EXPECT_TRUE(seen.insert(names[i]).second) << names[i];
  const TransferFunction fallback = default_tf(spheres()->volume());
  for (DataWindow w : {DataWindow{0, 255}, DataWindow{-1024, 3071}, DataWindow{0, 1}}) {
    for (int i = 0; i < count; ++i) {
      const TransferFunction tf = tf_preset(i, w, fallback);
      EXPECT_NO_THROW(tf.validate(names[i])) << names[i] << " over " << w.lo << ".." << w.hi;
      // Each preset spans the window it was built for.
      if (i > 0) {
        EXPECT_EQ(tf.opacity.front().s, w.lo) << names[i];
        EXPECT_EQ(tf.opacity.back().s, w.hi) << names[i];
        EXPECT_EQ(tf.color.front().s, w.lo) << names[i];
        EXPECT_EQ(tf.color.back().s, w.hi) << names[i];
      }
    }
  }
  // Index 0, and any index out of range, is the volume's own TF.
  EXPECT_EQ(tf_preset(0, {0, 255}, fallback).opacity.size(), fallback.opacity.size());
  EXPECT_EQ(tf_preset(count, {0, 255}, fallback).color.size(), fallback.color.size());
}

TEST(TfPresets, ChoosingOneReplacesTheTfUndoably) {
  const Volume& v = spheres()->volume();
  const TransferFunction fallback = default_tf(v);
  const DataWindow w = default_window(v);
  TfEditorModel m;
  m.set_tf(fallback, w, false);
  ASSERT_FALSE(m.can_undo());
  for (int i = 1; i < preset_count(); ++i) {
    const TransferFunction before = m.to_tf();
    const uint64_t revision = m.revision();
    apply_tf_preset(m, i, fallback);
    EXPECT_GT(m.revision(), revision) << i;
    EXPECT_TRUE(m.can_undo());
    // The editor now holds the preset: same tau and colour everywhere in the window.
    const TransferFunction want = tf_preset(i, w, fallback), got = m.to_tf();
    bool differs_from_before = false;
    for (double s = w.lo; s <= w.hi; s += (w.hi - w.lo) / 256) {
      EXPECT_NEAR(got.tau(s), want.tau(s), 1e-9) << "preset " << i << " at " << s;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(got.rgb(s)[k], want.rgb(s)[k], 1e-12) << "preset " << i << " at " << s;
      differs_from_before |= std::abs(got.tau(s) - before.tau(s)) > 1e-6;
      for (int k = 0; k < 3; ++k)
        differs_from_before |= std::abs(got.rgb(s)[k] - before.rgb(s)[k]) > 1e-6;
    }
    EXPECT_TRUE(differs_from_before) << "preset " << i;
    // Undo brings back the previous TF, redo the preset.
    ASSERT_TRUE(m.undo());
    EXPECT_NEAR(m.to_tf().tau(0.5 * (w.lo + w.hi)), before.tau(0.5 * (w.lo + w.hi)), 1e-9);
    ASSERT_TRUE(m.redo());
    EXPECT_NEAR(m.to_tf().tau(0.5 * (w.lo + w.hi)), want.tau(0.5 * (w.lo + w.hi)), 1e-9);
  }
}

// Metric: max per-channel absolute difference of premultiplied RGBA; consecutive presets must
// differ by more than 0.02 somewhere in a 48 x 48 render of the nested spheres.
TEST(TfPresets, EachRendersDifferentlyFromThePreviousOne) {
  const Volume& v = spheres()->volume();
  const TransferFunction fallback = default_tf(v);
  TfEditorModel m;
  m.set_tf(fallback, default_window(v), false);
  apply_tf_preset(m, 0, fallback);
  Frame previous = render_with(m.to_tf());
  for (int i = 1; i < preset_count(); ++i) {
    if (is_slicer(i)) continue;  // in HU: over 0..255 they are empty (SlicerPresets* below)
    apply_tf_preset(m, i, fallback);
    Frame f = render_with(m.to_tf());
    const test::Diff d = test::compare(f, previous);
    EXPECT_GT(d.max, 0.02f) << "preset " << i << " renders like preset " << i - 1;
    if (d.max <= 0.02f) test::write_failure_images("tf_preset_" + std::to_string(i), f, previous);
    previous = std::move(f);
  }
}

// Slicer's CT-Bone (presets.xml): opacity 0 up to -16.4458 HU, 0.715686 at 641.385 HU, colour
// (0.905882, 0.815686, 0.552941) there. On signed data the points are HU; on unsigned CT
// numbers (ct_head: 0 .. 3272) they sit 1024 higher.
TEST(TfPresets, SlicerPresetsHoldSlicersPointsInHu) {
  const int bone = preset_index("CT-Bone (Slicer)");
  EXPECT_EQ(hu_zero({-1024, 3071}), 0);
  EXPECT_EQ(hu_zero({0, 4095}), 1024);
  for (DataWindow w : {DataWindow{-1024, 3071}, DataWindow{0, 4095}}) {
    const double z = hu_zero(w);
    const TransferFunction tf = tf_preset(bone, w, {});
    EXPECT_EQ(tf.tau(-100 + z), 0) << w.lo;
    EXPECT_NEAR(tf.tau(641.385 + z), tau_from_opacity(0.715686, 1), 1e-9) << w.lo;
    // Halfway between the points: opacity (not tau) is what Slicer interpolates; ours
    // interpolates tau between the same points, so check only the points themselves.
    EXPECT_NEAR(tf.rgb(641.385 + z)[0], 0.905882, 1e-9);
    EXPECT_NEAR(tf.rgb(641.385 + z)[2], 0.552941, 1e-9);
    EXPECT_NEAR(tf.rgb(-16.4458 + z)[1], 0.254902, 1e-9);
    // Cut to the window, with the value at its ends.
    EXPECT_EQ(tf.opacity.front().s, w.lo);
    EXPECT_EQ(tf.opacity.back().s, w.hi);
    EXPECT_NEAR(tf.tau(w.hi), tau_from_opacity(0.715686 + (0.705882 - 0.715686) * (w.hi - z - 641.385) / (3071 - 641.385), 1), 1e-9);
  }
  // CT-AAA: transparent below 143.556 HU, 0.686275 at 166.222.
  const TransferFunction aaa = tf_preset(preset_index("CT-AAA (Slicer)"), {0, 4095}, {});
  EXPECT_EQ(aaa.tau(1024 + 140), 0);
  EXPECT_NEAR(aaa.tau(1024 + 166.222), tau_from_opacity(0.686275, 1), 1e-9);
}

// Metric as above, on a 16-bit ramp over 0 .. 4095 (unsigned CT numbers): each Slicer preset
// renders differently from the one before it, and none is empty.
TEST(TfPresets, SlicerPresetsRenderDifferently) {
  auto pv = test::prepare(make_ramp_x({48, 8, 8}, 0, 4095, true));
  const DataWindow w{0, 4095};
  RenderOptions o;
  o.width = o.height = 32;
  o.threads = 2;
  o.isa = Isa::scalar;
  o.method = Method::preint;
  const Camera cam = orbit_camera({}, pv->volume().bounding_radius());
  std::optional<Frame> previous;
  for (int i = 0; i < preset_count(); ++i) {
    if (!is_slicer(i)) continue;
    Scene sc = make_scene(pv, tf_preset(i, w, {}), o.method, 0.5, std::nullopt, w);
    Frame f = test::render(sc, cam, o);
    float alpha = 0;
    for (size_t k = 3; k < f.rgba.size(); k += 4) alpha = std::max(alpha, f.rgba[k]);
    EXPECT_GT(alpha, 0.1f) << "preset " << i;
    if (previous) {
      EXPECT_GT(test::compare(f, *previous).max, 0.02f) << "preset " << i;
    }
    previous = std::move(f);
  }
}

TEST(TfPresets, CtPresetsCarrySlicersLighting) {
  // Slicer's CT-Bone, CT-AAA and CT-Muscle: shade on, ambient 0.1, diffuse 0.9, specular 0.2,
  // power 10; Bone (CT) lights as CT-Bone. Presets without lighting leave it.
  for (const char* name : {"Bone (CT)", "CT-Bone (Slicer)", "CT-AAA (Slicer)", "CT-Muscle (Slicer)"}) {
    const auto l = tf_preset_lighting(preset_index(name));
    ASSERT_TRUE(l) << name;
    EXPECT_TRUE(l->shade) << name;
    EXPECT_EQ(l->ambient, 0.1) << name;
    EXPECT_EQ(l->diffuse, 0.9) << name;
    EXPECT_EQ(l->specular, 0.2) << name;
    EXPECT_EQ(l->specular_power, 10) << name;
  }
  for (const char* name : {"Volume default", "Grayscale ramp", "Cool to warm", "Iso shell"})
    EXPECT_FALSE(tf_preset_lighting(preset_index(name))) << name;
  Shading s;  // VTK's defaults, unlit, a fixed light
  s.headlight = false, s.light_azimuth = 40, s.light_elevation = 20;
  EXPECT_FALSE(apply_preset_lighting(s, preset_index("Grayscale ramp")));
  EXPECT_FALSE(s.on);
  EXPECT_TRUE(apply_preset_lighting(s, preset_index("CT-Bone (Slicer)")));
  EXPECT_TRUE(s.on);
  EXPECT_EQ(s.diffuse, 0.9);
  EXPECT_EQ(s.ambient, 0.1);
  // The light's direction is the user's, not the preset's.
  EXPECT_FALSE(s.headlight);
  EXPECT_EQ(s.light_azimuth, 40);
  EXPECT_EQ(s.light_elevation, 20);
  EXPECT_FALSE(apply_preset_lighting(s, preset_index("CT-AAA (Slicer)")));  // the same lighting
}

// In the viewer: choosing a CT preset turns shading on and the next scene is built for it;
// a preset without lighting leaves it on.
TEST(TfPresets, ChoosingACtPresetLightsTheViewer) {
  ViewerConfig cfg;
  cfg.settings.volume = "builtin:ramp";
  cfg.settings.engine.threads = 2;
  ViewerController c(cfg);
  c.set_view_size(32, 24);
  c.start();
  const auto wait = [&] {
    for (int i = 0; i < 60000 && !c.frame_complete(); ++i) {
      c.poll(), c.update();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return c.frame_complete();
  };
  ASSERT_TRUE(wait());
  ASSERT_FALSE(c.settings().shading.on);
  c.settings().shading.diffuse = 0.5;
  c.apply_preset(preset_index("Bone (CT)"));
  ASSERT_TRUE(wait());
  EXPECT_TRUE(c.settings().shading.on);
  EXPECT_EQ(c.settings().shading.diffuse, 0.9);
  EXPECT_TRUE(c.built_params().shade);
  c.apply_preset(preset_index("Grayscale ramp"));
  ASSERT_TRUE(wait());
  EXPECT_TRUE(c.settings().shading.on);
}
