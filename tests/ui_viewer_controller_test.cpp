// The viewer's controller without a window: loading, what it renders next and what is on screen,
// TF edits and undo reaching the image, failed loads keeping the previous volume, sessions
// round-tripping the view, drags and held widgets as interactions (governed frames, then the
// final image), the governor's settings, the voxel layout, the frame log and the scripted
// screenshot's steps.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include "error.h"
#include "frame_log.h"
#include "viewer_controller.h"

using namespace tauview;
using namespace tauview::ui;

namespace {

ViewerConfig small_config(const std::string& volume = "builtin:ramp") {
  ViewerConfig cfg;
  cfg.settings.volume = volume;
  cfg.settings.engine.threads = 2;
  cfg.settings.scene.step = 1;
  return cfg;
}

// Runs UI frames (poll, update) until `done` holds, waiting for the loader and the renderer in
// between, as the window's loop would. False after 60 s.
bool pump(ViewerController& c, const std::function<bool()>& done) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    c.poll();
    c.update();
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// Loads the configured volume and renders it complete at 48 x 40.
void open(ViewerController& c) {
  c.set_view_size(48, 40);
  c.start();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); })) << c.last_load_error() << c.scene_error();
}

std::vector<float> pixels(const ViewerController& c) { return c.shown().frame->rgba; }

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("tauview_ctl_" + name)).string();
}

}  // namespace

TEST(ViewerController, LoadsTheVolumeAndRendersItAtTheViewSize) {
  ViewerController c(small_config());
  EXPECT_FALSE(c.volume());
  open(c);
  ASSERT_TRUE(c.volume());
  EXPECT_EQ(c.volume()->spec, "builtin:ramp");
  EXPECT_NE(c.title().find("ramp"), std::string::npos) << c.title();
  EXPECT_EQ(c.shown().frame->width, 48);
  EXPECT_EQ(c.shown().frame->height, 40);
  EXPECT_TRUE(c.take_display_change());   // the new frame is to be uploaded once
  EXPECT_FALSE(c.take_display_change());
  EXPECT_FALSE(c.needs_redraw());          // nothing pending: the shell may sleep
  // The resolution setting scales the request.
  c.resolution() = 0.5f;
  c.camera_changed();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_EQ(c.shown().frame->width, 24);
  EXPECT_EQ(c.shown().frame->height, 20);
}

TEST(ViewerController, NoVolumeOpensTheDefaultBuiltin) {
  ViewerController c(small_config(""));
  open(c);
  EXPECT_EQ(c.volume()->spec, std::string("builtin:") + kDefaultBuiltin);
  // The first view is lit (the built-in's look), and the scene was built for it.
  EXPECT_TRUE(c.settings().shading.on);
  EXPECT_TRUE(c.built_params().shade);
  // A file keeps today's default: unlit.
  ViewerController ramp(small_config());
  open(ramp);
  EXPECT_FALSE(ramp.settings().shading.on);
}

TEST(ViewerController, TfEditsReachTheImageAndUndoRestoresIt) {
  ViewerController c(small_config());
  open(c);
  const std::vector<float> before = pixels(c);
  const DataWindow w = c.tf().window();
  ASSERT_GE(c.tf().add_point(Channel::opacity, w.lo + 0.3 * (w.hi - w.lo), 0.9), 0);
  c.update();
  EXPECT_TRUE(c.needs_redraw());  // the request just sent: the corner says "rendering"
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_NE(pixels(c), before);
  ASSERT_TRUE(c.tf().undo());
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_EQ(pixels(c), before);  // same snapshot parameters, same renderer: bit-identical
}

TEST(ViewerController, ASettingChangeRebuildsTheScene) {
  ViewerController c(small_config());
  open(c);
  EXPECT_EQ(c.scene().scene->tables->size, 256);
  c.settings().scene.table_size = 1024;
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_EQ(c.built_params().table_size, 1024);
  EXPECT_EQ(c.scene().scene->tables->size, 1024);
  c.settings().scene.table_size = 100;  // not a size the tables come in
  c.update();
  EXPECT_FALSE(c.scene_error().empty());
}

TEST(ViewerController, ShadeRebuildsTheSceneAndTheCoefficientsChangeTheImageLive) {
  ViewerController c(small_config("builtin:nested-spheres"));
  open(c);
  EXPECT_TRUE(c.scene().scene->tables->moment.empty());
  const std::vector<float> unlit = pixels(c);
  c.settings().shading.on = true;  // the Shade checkbox
  c.camera_changed();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete() && c.built_params().shade; })) << c.scene_error();
  EXPECT_TRUE(c.scene_error().empty()) << c.scene_error();
  EXPECT_FALSE(c.scene().scene->tables->moment.empty());
  const std::vector<float> lit = pixels(c);
  EXPECT_NE(lit, unlit);
  // A coefficient is a render option: a new frame from the same scene.
  const auto scene = c.scene().scene;
  c.settings().shading.ambient = 1.0;
  c.camera_changed();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete() && pixels(c) != lit; }));
  EXPECT_EQ(c.scene().scene, scene);
  EXPECT_TRUE(c.current_session().shading.on);
}

// The controller's live state is one Settings: what the panels set there is what renders (the
// derived request and scene) and what a session saves; the editor's threshold and window are
// copied in on update.
TEST(ViewerController, TheLiveSettingsAreWhatRendersAndWhatASessionSaves) {
  ViewerController c(small_config());
  open(c);
  Settings& s = c.settings();
  s.scene.method = Method::standard;
  s.scene.step = 0.75;
  s.engine.ert = 0;
  s.engine.ess = false;
  s.engine.isa = Isa::scalar;
  s.shading.on = true;
  s.shading.specular = 0.55;
  const DataWindow w = c.tf().window();
  c.tf().set_threshold(w.lo + 0.25 * (w.hi - w.lo));
  c.camera_changed();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete() && c.built_params().method == Method::standard; }));
  EXPECT_DOUBLE_EQ(c.settings().scene.threshold.value_or(-1), w.lo + 0.25 * (w.hi - w.lo));
  EXPECT_FALSE(c.settings().scene.window.has_value());  // the volume's own window
  const SceneParams& built = c.built_params();
  EXPECT_EQ(built.step, 0.75);
  EXPECT_TRUE(built.shade);
  EXPECT_EQ(built.threshold, c.settings().scene.threshold);
  EXPECT_FLOAT_EQ(c.scene().scene->tables->step, 0.75f);
  EXPECT_FALSE(c.scene().scene->tables->moment.empty());  // lit tables
  const RenderOptions o = c.render_options();
  EXPECT_EQ(o.method, Method::standard);
  EXPECT_EQ(o.ert, 0.0f);
  EXPECT_FALSE(o.ess);
  EXPECT_EQ(o.isa, Isa::scalar);
  EXPECT_EQ(o.threads, 2);
  EXPECT_TRUE(o.shading == c.settings().shading);
  EXPECT_EQ(o.layout, c.layout());
  EXPECT_EQ(c.shown().stats.isa, Isa::scalar);
  // The session is the live settings with the volume, the editor's TF and the arcball's camera.
  const Settings ses = c.current_session();
  EXPECT_TRUE(ses.scene == c.settings().scene);
  EXPECT_TRUE(ses.engine == c.settings().engine);
  EXPECT_TRUE(ses.shading == c.settings().shading);
  EXPECT_EQ(ses.volume, "builtin:ramp");
  ASSERT_TRUE(ses.tf.has_value());
  EXPECT_TRUE(*ses.tf == c.tf().to_tf());
  EXPECT_FALSE(ses.tf_path.has_value());
  EXPECT_TRUE(ses.camera.orientation.has_value());
  // A window other than the volume's is a setting too.
  ASSERT_TRUE(c.tf().set_window({w.lo + 10, w.hi - 10}));
  c.update();
  ASSERT_TRUE(c.settings().scene.window.has_value());
  EXPECT_EQ(c.settings().scene.window->lo, w.lo + 10);
  EXPECT_TRUE(c.current_session().scene.window == c.settings().scene.window);
  // The layout is the settings' engine.layout (unset = automatic), applied on update.
  c.settings().engine.layout = Layout::redundant;
  c.update();
  EXPECT_EQ(c.layout_mode(), LayoutMode::redundant);
  EXPECT_EQ(c.layout(), Layout::redundant);
  EXPECT_EQ(c.render_options().layout, Layout::redundant);
  c.set_layout_mode(LayoutMode::automatic);
  EXPECT_FALSE(c.settings().engine.layout.has_value());
}

TEST(ViewerController, AFailedLoadKeepsThePreviousVolume) {
  ViewerController c(small_config());
  open(c);
  const std::vector<float> before = pixels(c);
  ASSERT_TRUE(c.start_load("/nonexistent/missing_8x8x8_uint8.raw", {}));
  ASSERT_TRUE(pump(c, [&] { return !c.loading() && !c.last_load_error().empty(); }));
  EXPECT_NE(c.last_load_error().find("/nonexistent/missing_8x8x8_uint8.raw"), std::string::npos);
  EXPECT_TRUE(c.dialogs().error_pending);
  EXPECT_NE(c.dialogs().error_text.find("previous volume stays open"), std::string::npos);
  EXPECT_EQ(c.volume()->spec, "builtin:ramp");
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_EQ(pixels(c), before);
}

TEST(ViewerController, ANewVolumeGetsItsDefaultTfUndoably) {
  ViewerController c(small_config());
  open(c);
  EXPECT_FALSE(c.tf().can_undo());
  ASSERT_TRUE(c.start_load("builtin:marschner-lobb", {}));
  ASSERT_TRUE(pump(c, [&] { return c.volume()->spec == "builtin:marschner-lobb" && c.frame_complete(); }));
  EXPECT_TRUE(c.tf().can_undo());
  EXPECT_NE(c.title().find("marschner-lobb"), std::string::npos);
}

TEST(ViewerController, SessionsRoundTripTheView) {
  ViewerController c(small_config());
  open(c);
  c.rotate(0, 0, 0.3, 0.1);
  c.end_drag();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  const std::vector<float> saved = pixels(c);
  const std::string path = temp_path("session.json");
  c.save_session_file(path);
  ASSERT_FALSE(c.dialogs().error_pending) << c.dialogs().error_text;
  EXPECT_NE(c.status_message().find("Saved session"), std::string::npos);
  c.zoom(5);
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_NE(pixels(c), saved);
  c.load_session_file(path);
  ASSERT_TRUE(pump(c, [&] { return !c.loading() && c.frame_complete(); }));
  EXPECT_EQ(pixels(c), saved);
  std::filesystem::remove(path);
}

TEST(ViewerController, ASessionWhoseVolumeFailsChangesNothing) {
  ViewerController c(small_config());
  open(c);
  const std::string path = temp_path("gone.json");
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs(R"({"volume": "/nonexistent/gone_8x8x8_uint8.raw", "camera": {"zoom": 3}})", f);
    std::fclose(f);
  }
  const double zoom = c.arcball().zoom;
  c.load_session_file(path);
  ASSERT_TRUE(pump(c, [&] { return !c.loading(); }));
  EXPECT_TRUE(c.dialogs().error_pending);
  EXPECT_EQ(c.arcball().zoom, zoom);
  // The next volume opens with its own defaults, not the failed session's.
  c.dialogs().error_pending = false;
  ASSERT_TRUE(c.start_load("builtin:ramp", {}));
  ASSERT_TRUE(pump(c, [&] { return !c.loading() && c.frame_complete(); }));
  EXPECT_EQ(c.arcball().zoom, zoom);
  std::filesystem::remove(path);
}

TEST(ViewerController, ADragRendersInteractiveFramesThenTheFinalImage) {
  ViewerController c(small_config());
  open(c);
  const std::vector<float> home = pixels(c);
  c.rotate(0, 0, 0.2, 0);
  c.update();
  EXPECT_TRUE(c.dragging());
  EXPECT_TRUE(c.render_busy());
  ASSERT_TRUE(pump(c, [&] { return c.shown().pass == Pass::interactive; }));
  EXPECT_FALSE(c.frame_complete());
  EXPECT_GE(c.shown().input_t_ms, 0);
  c.end_drag();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_EQ(c.shown().frame->width, 48);
  EXPECT_EQ(c.shown().pass, Pass::final);
  EXPECT_NE(pixels(c), home);
  // Back to the start view: the final image is the full render's, bit for bit.
  c.reset_view();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  EXPECT_EQ(pixels(c), home);
}

TEST(ViewerController, AWidgetHeldWhileEditingIsAnInteraction) {
  ViewerController c(small_config());
  open(c);
  // A threshold slider dragged: edits while the widget is held are governed frames...
  c.set_widget_held(true);
  const DataWindow w = c.tf().window();
  c.tf().set_threshold(w.lo + 0.2 * (w.hi - w.lo), false);
  c.update();
  EXPECT_TRUE(c.render_busy());
  ASSERT_TRUE(pump(c, [&] { return c.shown().tag != 0 && c.shown().input_t_ms >= 0; }));
  // ... and letting go ends the interaction: the final image follows.
  c.set_widget_held(false);
  EXPECT_TRUE(c.needs_redraw());  // the release is still to be sent
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
  c.update();               // one more UI frame (the one that sent the release may have shown it)
  c.take_display_change();  // the shell shows the final image
  EXPECT_FALSE(c.needs_redraw());  // and may sleep
}

TEST(ViewerController, TheGovernorSettingsReachTheLoop) {
  ViewerController c(small_config());
  GovernorSettings g = c.governor();
  EXPECT_TRUE(g.enabled);
  g.enabled = false, g.target_fps = 60;
  c.set_governor(g);
  EXPECT_FALSE(c.governor().enabled);
  EXPECT_EQ(c.governor().target_fps, 60);
  open(c);
  // Governor off: a drag's frames are full quality.
  c.rotate(0, 0, 0.2, 0);
  ASSERT_TRUE(pump(c, [&] { return c.shown().input_t_ms >= 0; }));
  EXPECT_EQ(c.shown().scale, 1);
  c.end_drag();
  ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
}

TEST(ViewerController, ScriptedScreenshotWaitsForFramesOfTheCompleteImage) {
  ViewerConfig cfg = small_config();
  cfg.screenshot = temp_path("unused.png");
  cfg.frames = 3;
  ViewerController c(cfg);
  open(c);
  // The shell calls screenshot_step once per displayed frame.
  EXPECT_EQ(c.screenshot_step(), ViewerController::ScriptStep::wait);
  EXPECT_EQ(c.screenshot_step(), ViewerController::ScriptStep::wait);
  EXPECT_EQ(c.screenshot_step(), ViewerController::ScriptStep::take);
  EXPECT_EQ(c.exit_code(), -1);
}

TEST(ViewerController, ScriptedScreenshotFailsOnABadScene) {
  ViewerConfig cfg = small_config();
  cfg.screenshot = temp_path("unused.png");
  cfg.settings.scene.table_size = 100;  // not a size the tables come in
  ViewerController c(cfg);
  c.set_view_size(48, 40);
  c.start();
  ASSERT_TRUE(pump(c, [&] { return c.screenshot_step() == ViewerController::ScriptStep::failed; }));
  EXPECT_EQ(c.exit_code(), 1);
}

TEST(FrameLog, RowsHaveTheDocumentedColumns) {
  EXPECT_STREQ(kFrameLogHeader, "t_ms,input_t_ms,render_ms,scale,step,pass,cancelled");
  FrameLogRow r;
  r.t_ms = 1234.5678, r.render_ms = 12.25, r.scale = 0.5, r.step = 0.5, r.pass = "interactive", r.cancelled = 3;
  EXPECT_EQ(format_frame_log_row(r), "1234.568,,12.250,0.5,0.5,interactive,3");
  r.input_t_ms = 1200.0;
  EXPECT_EQ(format_frame_log_row(r), "1234.568,1200.000,12.250,0.5,0.5,interactive,3");
}

TEST(FrameLog, AnUnwritableFileIsAnErrorNamingIt) {
  ViewerConfig cfg = small_config();
  cfg.frame_log = "/nonexistent/dir/frames.csv";
  try {
    ViewerController c(cfg);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/frames.csv"), std::string::npos) << e.what();
  }
}

TEST(FrameLog, TheControllerLogsOneRowPerNewFrameWithItsInputAndPass) {
  ViewerConfig cfg = small_config();
  const std::string path = temp_path("frames.csv");
  cfg.frame_log = path;
  {
    ViewerController c(cfg);
    open(c);
    c.frame_displayed();  // the first frame: no input yet
    c.frame_displayed();  // the same frame again: no row
    const double before_drag = c.ms_since_start();
    c.rotate(0, 0, 0.2, 0);
    ASSERT_TRUE(pump(c, [&] { return c.shown().pass == Pass::interactive; }));
    c.frame_displayed();  // a governed frame of the drag
    c.end_drag();
    ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
    c.frame_displayed();  // the full frame after release
    EXPECT_GT(c.ms_since_start(), before_drag);
  }
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_TRUE(f);
  std::vector<std::string> lines;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) lines.emplace_back(buf);
  std::fclose(f);
  ASSERT_EQ(lines.size(), 4u) << lines[0] << (lines.size() > 1 ? lines[1] : "") << (lines.size() > 2 ? lines[2] : "");
  EXPECT_EQ(lines[0], std::string(kFrameLogHeader) + "\n");
  auto field = [&](int line, int col) {
    std::string s = lines[size_t(line)];
    for (int i = 0; i < col; ++i) s = s.substr(s.find(',') + 1);
    return s.substr(0, s.find_first_of(",\n"));
  };
  EXPECT_EQ(field(1, 1), "");  // no input before the first frame
  EXPECT_EQ(field(1, 3), "1");
  EXPECT_EQ(field(1, 4), "1");  // --step 1
  EXPECT_EQ(field(1, 5), "final");
  EXPECT_NE(field(2, 1), "");
  EXPECT_GT(std::stod(field(2, 3)), 0);
  EXPECT_LE(std::stod(field(2, 3)), 1);
  EXPECT_EQ(field(2, 5), "interactive");
  EXPECT_EQ(field(3, 3), "1");
  EXPECT_EQ(field(3, 5), "final");
  // Display times increase; an input time is never after its frame's display.
  EXPECT_LT(std::stod(field(1, 0)), std::stod(field(2, 0)));
  EXPECT_LE(std::stod(field(2, 1)), std::stod(field(2, 0)));
  std::filesystem::remove(path);
}

TEST(ViewerController, ChoosesTheVoxelLayoutByMemoryUnlessTold) {
  {
    ViewerController c(small_config());
    c.set_ram_bytes(uint64_t(1) << 34);  // 16 GiB: the ramp's layouts fit many times
    open(c);
    EXPECT_EQ(c.layout_mode(), LayoutMode::automatic);
    EXPECT_EQ(c.layout(), Layout::redundant);
    const std::vector<float> redundant = pixels(c);
    // The toggle: plain renders the same image (the layouts hold the same samples).
    c.set_layout_mode(LayoutMode::plain);
    EXPECT_EQ(c.layout(), Layout::plain);
    ASSERT_TRUE(pump(c, [&] { return c.frame_complete(); }));
    EXPECT_EQ(pixels(c), redundant);
  }
  {
    ViewerController c(small_config());
    c.set_ram_bytes(4096);  // a machine too small for the redundant copy
    open(c);
    EXPECT_EQ(c.layout(), Layout::plain);
    c.set_layout_mode(LayoutMode::redundant);
    EXPECT_EQ(c.layout(), Layout::redundant);
    EXPECT_TRUE(c.needs_redraw());  // a new request is due
  }
  {
    ViewerConfig cfg = small_config();
    cfg.settings.engine.layout = Layout::plain;  // --layout plain
    ViewerController c(cfg);
    c.set_ram_bytes(uint64_t(1) << 34);
    open(c);
    EXPECT_EQ(c.layout_mode(), LayoutMode::plain);
    EXPECT_EQ(c.layout(), Layout::plain);
  }
}
