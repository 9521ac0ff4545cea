// The Rendering panel's settings reach what the render thread receives: each control's mapping
// (ERT, sample distance, threads, resolution, threshold), the scene snapshot built from the
// panel (method, sample distance, table size, threshold, data window) and the request (ERT, ESS,
// threads, ISA, method, size); then the render thread's frames show each setting took effect.
#include <gtest/gtest.h>

#include <cmath>

#include "render_settings.h"
#include "render_thread.h"
#include "scene_builder.h"
#include "test_util.h"
#include "tf_editor_model.h"
#include "volume_loader.h"

using namespace tauview;
using namespace tauview::ui;

namespace {

using test::spheres;

Camera camera() { return orbit_camera({}, spheres()->volume().bounding_radius()); }

TfEditorModel editor(const TransferFunction& tf) {
  TfEditorModel m;
  m.set_tf(tf, default_window(spheres()->volume()), false);
  return m;
}

// Renders the panel's settings as the viewer does: the scene and the request derived from them,
// the render thread.
PublishedFrame render(const Settings& panel, const TfEditorModel& tf, RenderSize size = {40, 40}) {
  const SceneParams p = scene_params_for(panel, tf);
  const BuiltScene b = build_scene(spheres(), tf.to_tf(), p);
  RenderThread rt;
  rt.submit(make_render_request(b.scene, p.method, render_options_for(panel), size, camera(), 1));
  EXPECT_TRUE(rt.wait_idle(120));
  PublishedFrame f = rt.latest();
  EXPECT_TRUE(f.frame);
  EXPECT_TRUE(f.error.empty()) << f.error;
  return f;
}

Settings fast_settings() {
  Settings s;
  s.engine.threads = 2;
  s.engine.isa = Isa::scalar;
  return s;
}

}  // namespace

TEST(RenderSettings, ControlsMapToTheirState) {
  EngineSettings o;
  set_early_termination(o, false);
  EXPECT_EQ(o.ert, 0.0f);
  EXPECT_FALSE(early_termination(o));
  set_early_termination(o, true);
  EXPECT_EQ(o.ert, kErtOn);
  EXPECT_TRUE(early_termination(o));
  EXPECT_EQ(kErtOn, RenderOptions{}.ert);  // on means the renderer's default
  EXPECT_EQ(kErtOn, EngineSettings{}.ert);

  SceneSettings p;
  set_sample_distance(p, 0.25);
  EXPECT_EQ(p.step, 0.25);
  set_sample_distance(p, 0.001);
  EXPECT_EQ(p.step, 0.01);

  o.threads = 0;
  EXPECT_EQ(threads_shown(o, 8), 8);
  o.threads = 3;
  EXPECT_EQ(threads_shown(o, 8), 3);

  EXPECT_EQ(resolution_percent(1.0f), 100);
  EXPECT_EQ(resolution_percent(0.5f), 50);
  EXPECT_EQ(resolution_percent(resolution_from_percent(37)), 37);
  EXPECT_FLOAT_EQ(resolution_from_percent(25), 0.25f);

  TfEditorModel m;
  m.set_tf(test::constant_tf(0.5), {10, 210}, false);
  set_threshold_enabled(m, true);
  ASSERT_TRUE(m.threshold());
  EXPECT_DOUBLE_EQ(*m.threshold(), 30.0);
  set_threshold_enabled(m, false);
  EXPECT_FALSE(m.threshold());
  ASSERT_TRUE(m.undo());
  EXPECT_DOUBLE_EQ(m.threshold().value_or(-1), 30.0);
}

TEST(RenderSettings, EverySettingReachesTheSceneAndTheRequest) {
  TfEditorModel m = editor(default_tf(spheres()->volume()));
  ASSERT_TRUE(m.set_window({10, 200}));
  set_threshold_enabled(m, true);  // 10 + 0.1 * 190 = 29

  Settings panel;
  panel.scene.method = Method::standard;
  set_sample_distance(panel.scene, 0.25);
  panel.scene.table_size = 1024;
  panel.scene.threshold = 100.0;  // the editor's threshold and window win
  const SceneParams p = scene_params_for(panel, m);
  EXPECT_FALSE(p.shade);
  EXPECT_EQ(p.method, Method::standard);
  EXPECT_EQ(p.step, 0.25);
  EXPECT_EQ(p.table_size, 1024);
  ASSERT_TRUE(p.threshold && p.window);
  EXPECT_DOUBLE_EQ(*p.threshold, 29.0);
  EXPECT_EQ(p.window->lo, 10.0);
  EXPECT_EQ(p.window->hi, 200.0);

  const BuiltScene b = build_scene(spheres(), m.to_tf(), p);
  EXPECT_EQ(b.scene->tables->size, 1024);
  EXPECT_FLOAT_EQ(b.scene->tables->step, 0.25f);
  EXPECT_EQ(b.scene->tables->window.lo, 10.0);
  EXPECT_EQ(b.scene->tables->window.hi, 200.0);
  EXPECT_DOUBLE_EQ(b.scene->threshold.value_or(-1), 29.0);
  EXPECT_GT(b.scene->tables->threshold_coord, 0.0f);

  set_early_termination(panel.engine, false);
  panel.engine.ess = false;
  panel.engine.threads = 1;
  panel.engine.isa = Isa::scalar;
  RenderOptions o = render_options_for(panel);
  o.method = Method::preint_full;  // the request takes the scene's method, not this
  const RenderSize size = render_size(200, 100, resolution_from_percent(50));
  const Camera cam = camera();
  const RenderRequest r = make_render_request(b.scene, p.method, o, size, cam, 42);
  EXPECT_EQ(r.scene, b.scene);
  EXPECT_EQ(r.tag, 42u);
  EXPECT_EQ(r.options.method, Method::standard);
  EXPECT_EQ(r.options.ert, 0.0f);
  EXPECT_FALSE(r.options.ess);
  EXPECT_EQ(r.options.threads, 1);
  EXPECT_EQ(r.options.isa, Isa::scalar);
  EXPECT_EQ(r.options.width, 100);
  EXPECT_EQ(r.options.height, 50);
  EXPECT_EQ(r.camera.position.x, cam.position.x);
  EXPECT_EQ(r.camera.position.z, cam.position.z);

  // The other way round for the toggles.
  set_early_termination(panel.engine, true);
  panel.engine.ess = true;
  panel.engine.threads = 2;
  const RenderRequest r2 =
      make_render_request(b.scene, Method::preint, render_options_for(panel), {64, 32}, cam, 43);
  EXPECT_EQ(r2.options.ert, kErtOn);
  EXPECT_TRUE(r2.options.ess);
  EXPECT_EQ(r2.options.threads, 2);
  EXPECT_EQ(r2.options.method, Method::preint);
  EXPECT_EQ(r2.options.width, 64);
  EXPECT_EQ(r2.options.height, 32);
}

TEST(RenderSettings, TheRenderThreadRendersWhatThePanelSet) {
  const TfEditorModel tf = editor(default_tf(spheres()->volume()));
  const Settings base = [] {
    Settings s = fast_settings();
    s.scene.method = Method::preint;  // the 1D method: it differs from standard on the sharp shells
    return s;
  }();

  // Size: the resolution slider at 50% of a 120 x 80 view.
  const PublishedFrame half = render(base, tf, render_size(120, 80, resolution_from_percent(50)));
  EXPECT_EQ(half.frame->width, 60);
  EXPECT_EQ(half.frame->height, 40);

  // ISA: every available one is the one used; automatic means the best.
  for (Isa i : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
    if (!isa_available(i)) continue;
    Settings o = base;
    o.engine.isa = i;
    EXPECT_EQ(render(o, tf).stats.isa, i) << isa_name(i);
  }
  Settings automatic = base;
  automatic.engine.isa = Isa::automatic;
  EXPECT_EQ(render(automatic, tf).stats.isa, best_isa());

  // ESS: the transparent space around the spheres is skipped, so fewer samples.
  Settings no_ess = base;
  no_ess.engine.ess = false;
  EXPECT_LT(render(base, tf).stats.samples, render(no_ess, tf).stats.samples);

  // ERT: with a nearly opaque TF, rays stop early when it is on.
  const TfEditorModel opaque = editor(test::constant_tf(0.9));
  Settings no_ert = base;
  set_early_termination(no_ert.engine, false);
  EXPECT_LT(render(base, opaque).stats.samples, render(no_ert, opaque).stats.samples);

  // Sample distance: a quarter of the distance takes about four times the samples (ESS and ERT
  // off so that only the ray length counts).
  Settings plain = no_ess;
  set_early_termination(plain.engine, false);
  Settings fine = plain;
  set_sample_distance(fine.scene, base.scene.step / 4);
  const double ratio = double(render(fine, tf).stats.samples) / double(render(plain, tf).stats.samples);
  EXPECT_NEAR(ratio, 4.0, 0.2);

  // Method: post-classification and pre-integration differ on the spheres' sharp shells
  // (metric: max per-channel absolute difference of premultiplied RGBA).
  Settings standard = base;
  standard.scene.method = Method::standard;
  EXPECT_GT(test::compare(*render(standard, tf).frame, *render(base, tf).frame).max, 0.01f);

  // Threshold: skipping the segments below it changes the image.
  TfEditorModel thresholded = tf;
  set_threshold_enabled(thresholded, true);
  thresholded.set_threshold(0.5 * (tf.window().lo + tf.window().hi));
  const PublishedFrame with = render(base, thresholded), without = render(base, tf);
  EXPECT_GT(test::compare(*with.frame, *without.frame).max, 0.01f);
}

TEST(RenderSettings, AutomaticLayoutIsRedundantUnderAQuarterOfRam) {
  const uint64_t gib = uint64_t(1) << 30;
  // bonsai 256^3 uint8: 16 MiB plain, 8 x 255^3 bytes = 126.5 MiB redundant.
  const uint64_t plain = uint64_t(256) * 256 * 256, red = uint64_t(255) * 255 * 255 * 8;
  EXPECT_EQ(choose_layout(LayoutMode::automatic, plain, red, 24 * gib), Layout::redundant);
  EXPECT_EQ(choose_layout(LayoutMode::automatic, plain, red, gib / 2), Layout::plain);  // 142.5 MiB >= 128 MiB
  EXPECT_EQ(choose_layout(LayoutMode::automatic, plain, red, 4 * (plain + red)), Layout::plain);  // not under
  EXPECT_EQ(choose_layout(LayoutMode::automatic, plain, red, 4 * (plain + red) + 4), Layout::redundant);
  // A generated 1024^3 uint8 needs 1 GiB + 8 GiB: plain on a 24 GiB machine.
  EXPECT_EQ(choose_layout(LayoutMode::automatic, gib, 8 * gib, 24 * gib), Layout::plain);
  EXPECT_EQ(choose_layout(LayoutMode::automatic, plain, red, 0), Layout::plain);  // memory unknown
  // An explicit choice is kept whatever the memory.
  EXPECT_EQ(choose_layout(LayoutMode::plain, plain, red, 24 * gib), Layout::plain);
  EXPECT_EQ(choose_layout(LayoutMode::redundant, gib, 8 * gib, gib), Layout::redundant);
  EXPECT_GT(physical_memory_bytes(), uint64_t(0));
}

// The Lighting section: Shade puts lighting in the request and the moment table (and, for
// preint-full, the back-weighted 2D table) in the scene; the lit frame differs from the unlit one.
TEST(RenderSettings, ShadingReachesTheSceneTheRequestAndTheImage) {
  const TfEditorModel tf = editor(default_tf(spheres()->volume()));
  Settings panel = fast_settings();
  panel.scene.method = Method::preint;  // the 1D method first: the moment table alone
  const BuiltScene unlit_scene = build_scene(spheres(), tf.to_tf(), scene_params_for(panel, tf));
  EXPECT_TRUE(unlit_scene.scene->tables->moment.empty());

  // The Shade checkbox is one field: the scene's tables and the request both follow it.
  Settings unlit = panel;
  panel.shading.on = true;
  panel.shading.specular = 0.6;
  const SceneParams p = scene_params_for(panel, tf);
  EXPECT_TRUE(p.shade);
  const BuiltScene lit_scene = build_scene(spheres(), tf.to_tf(), p);
  EXPECT_FALSE(lit_scene.scene->tables->moment.empty());
  EXPECT_TRUE(lit_scene.scene->tables->full_back.empty());  // only preint-full needs it
  const RenderRequest r =
      make_render_request(lit_scene.scene, p.method, render_options_for(panel), {40, 40}, camera(), 7);
  EXPECT_TRUE(r.options.shading.on);
  EXPECT_EQ(r.options.shading.specular, 0.6);

  // Rendered: lighting changes the image (metric: max per-channel absolute difference of
  // premultiplied RGBA; the spheres' shells are lit from the camera, so well above 0.01).
  EXPECT_GT(test::compare(*render(panel, tf).frame, *render(unlit, tf).frame).max, 0.01f);

  // preint-full: the scene carries both tables, and a shaded frame renders without error.
  Settings full = panel;
  full.scene.method = Method::preint_full;
  const BuiltScene full_scene = build_scene(spheres(), tf.to_tf(), scene_params_for(full, tf));
  EXPECT_FALSE(full_scene.scene->tables->moment.empty());
  EXPECT_FALSE(full_scene.scene->tables->full_back.empty());
  Settings full_unlit = full;
  full_unlit.shading.on = false;
  EXPECT_GT(test::compare(*render(full, tf).frame, *render(full_unlit, tf).frame).max, 0.01f);
}
