// The viewer's state and controller, without GL, ImGui or GLFW: what volume is open and how it
// is shown (TF editor, camera, render settings), what to render next, which frame is on screen,
// sessions, TF files, load state and the dialogs' state. The ImGui panels (viewer_panels.h)
// draw it and call its methods; the window shell (viewer_app.cpp) owns the window and GL. Tests
// drive it headless (tests/ui_viewer_controller_test.cpp).
//
// One UI thread calls every method; the loader and the render loop (render_loop.h: governed
// frames while the user interacts, progressive refinement after) hand their results over through
// poll() and update(). Input reaches the loop as events with timestamps: a view drag, the wheel,
// and any edit made while a widget is held (a TF point, the threshold or sample distance slider)
// are interactions; other changes refine at once.
#pragma once

#include <array>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arcball.h"
#include "camera.h"
#include "frame_log.h"
#include "session.h"
#include "settings.h"
#include "io/volume_io.h"
#include "render.h"
#include "render_settings.h"
#include "render_loop.h"
#include "scene_builder.h"
#include "tf_editor_model.h"
#include "transfer_function.h"
#include "volume_loader.h"

namespace tauview::ui {

struct ViewerConfig {
  // What to show and how (settings.h): the volume (empty: kDefaultBuiltin, lit by its look),
  // its TF (a tf_path is read when the volume is loaded), camera, scene, engine (no layout: the
  // viewer chooses by memory), lighting and the governor's target.
  Settings settings;
  std::array<float, 3> background{0.08f, 0.085f, 0.1f};
  std::optional<std::array<int, 2>> window_size;  // default: saved size, else 1280x800
  // Scripted use: render `frames` display frames after the image is complete, save the window
  // as PNG, exit 0.
  std::optional<std::string> screenshot;
  int frames = 3;
  // Also save the rendered image (not the window) when the screenshot is taken.
  std::optional<std::string> render_screenshot;
  std::optional<std::string> ini_path;  // default: $XDG_CONFIG_HOME/tauview/imgui.ini
  bool no_ini = false;
  // One CSV row per displayed frame (frame_log.h).
  std::optional<std::string> frame_log;
};

// A text field backed by a fixed buffer (ImGui 1.86 has no std::string InputText).
struct PathField {
  char text[1024] = {};
  void set(const std::string& s) { std::snprintf(text, sizeof text, "%s", s.c_str()); }
  std::string get() const { return text; }
};

// Which dialogs the next UI frame opens (requests, cleared by the panel that opens them) and
// the fields they edit.
struct DialogState {
  bool open_volume = false, session_load = false, session_save = false, tf_load = false, tf_save = false,
       render_save = false, window_save = false;
  bool shortcuts = false, about = false;  // non-modal windows: open while true
  PathField volume_path, session_path, tf_path, render_path, window_path;
  int raw_dims[3] = {0, 0, 0};
  int raw_type = 0;  // index into uint8, uint16, int16, float32
  // The error modal: shown once per show_error().
  std::string error_title, error_text;
  bool error_pending = false;
};

class ViewerController {
 public:
  using Clock = std::chrono::steady_clock;

  // wake runs on the render loop's thread after each published frame (the shell wakes its event loop).
  // Throws Error when the --frame-log file cannot be created.
  explicit ViewerController(const ViewerConfig& cfg, std::function<void()> wake = {});
  ~ViewerController();
  ViewerController(const ViewerController&) = delete;
  ViewerController& operator=(const ViewerController&) = delete;

  const ViewerConfig& config() const { return cfg_; }

  // [SECTION] Volume, load state
  // Starts loading the command line's volume (the default built-in when none).
  void start();
  // Starts a background load; false (and an error dialog) while another load runs.
  bool start_load(const std::string& spec, const RawOptions& raw);
  // Takes a finished load: installs its volume, or reports its error (the previous volume stays).
  void poll();
  // True until poll() has taken the load's result: a caller that sees it false also sees the
  // load's outcome (the volume installed, or the error shown). loader_.loading() alone turns
  // false before poll() takes the result, which let ui_viewer_controller_test see neither.
  bool loading() const { return loader_.loading() || loader_.result_ready(); }
  double load_progress() const { return loader_.progress(); }
  const std::string& loading_spec() const { return loader_.spec(); }
  const std::optional<LoadedVolume>& volume() const { return volume_; }
  const std::string& last_load_error() const { return last_load_error_; }
  // "tauview — NAME" once a volume is open.
  std::string title() const;

  // [SECTION] What is shown: the TF, camera and settings the panels edit
  // The live settings (settings.h), the one model the panels edit and sessions save: the scene
  // (method, d, table size), the engine (ERT, ESS, threads, ISA; layout unset = automatic, see
  // layout_mode) and lighting (shading.on is the Shade checkbox: the request's lighting and the
  // scene's lighting tables both follow it). Two parts have owners with their own undo and
  // interaction, and are copied in on each update(): the threshold and data window from the TF
  // editor, the camera from the arcball (current_session()). What is rendered is derived from
  // these where a frame is requested (scene_params_for, render_options()).
  Settings& settings() { return settings_; }
  const Settings& settings() const { return settings_; }
  // What the next frame renders with: the settings' options, the resolved voxel layout and the
  // built scene's method.
  RenderOptions render_options() const;
  // The voxel layout in use (the settings' one, or the automatic choice for this volume).
  Layout layout() const { return layout_; }
  TfEditorModel& tf() { return tf_; }
  const TfEditorModel& tf() const { return tf_; }
  // The TF plot's histogram over the editor's data window (recomputed when the window moves).
  const std::vector<uint64_t>& histogram();
  Arcball& arcball() { return arcball_; }
  float& resolution() { return resolution_; }
  // The frame-time governor (View menu: on/off, target 15/30/60 fps).
  const GovernorSettings& governor() const { return governor_; }
  void set_governor(const GovernorSettings& g);
  std::array<float, 3>& background() { return background_; }
  int& preset() { return preset_; }
  // The voxel layout control: automatic (by memory, see choose_layout), plain or redundant: the
  // settings' engine.layout (unset = automatic).
  LayoutMode layout_mode() const;
  void set_layout_mode(LayoutMode m);
  // The machine's memory the automatic choice is made against (tests set it).
  void set_ram_bytes(uint64_t bytes) { ram_bytes_ = bytes; }
  void apply_preset(int index);
  // Camera edits (menu, keys, panel): each asks for a new frame.
  void reset_view();
  void toggle_ortho();
  void camera_changed() { request_dirty_ = true, note_input(); }
  // The view's size in framebuffer pixels (the render target follows it).
  void set_view_size(int w, int h);
  int view_width() const { return view_px_w_; }
  int view_height() const { return view_px_h_; }
  // Pointer input on the view, in the arcball's normalised coordinates (see arcball.h).
  void rotate(double x0, double y0, double x1, double y1);
  void pan(double dx, double dy);
  void zoom(double wheel_steps);
  // The pointer let go of the view: the interaction ends, refinement starts.
  void end_drag();
  // Whether a widget is held this UI frame (the shell reports ImGui's active item): edits made
  // while one is held are an interaction, its release ends it.
  void set_widget_held(bool held) { widget_held_ = held; }
  bool dragging() const { return dragging_view_; }
  // The background changed: the display recomposites the frame on screen.
  void background_changed() { display_dirty_ = true; }

  // [SECTION] What to render next, and what is on screen
  // Once per UI frame, after the panels: rebuilds the snapshot if the TF or a scene setting
  // changed, sends the render loop the new view (as input or as a plain change) if anything the
  // image depends on changed, takes the newest frame.
  void update();
  // True once per change of what the display must show (a new frame, or a new background).
  bool take_display_change();
  const DisplayFrame& shown() const { return shown_; }
  const BuiltScene& scene() const { return scene_; }
  const SceneParams& built_params() const { return scene_built_params_; }
  const std::string& scene_error() const { return scene_error_; }
  bool render_busy() const { return loop_ && loop_->busy(); }
  // The frame on screen is the final image of the newest view, nothing pending.
  bool frame_complete() const;
  // Something the next UI frame must draw or send now: an edit not yet sent, a new frame to
  // show, a view just sent, an interaction that may have ended. A frame in flight alone is not:
  // its publication wakes the shell.
  bool needs_redraw() const;
  // How long the shell may sleep without input: until the loading bar moves, the status
  // message expires, or a text cursor blinks; else 10 s.
  double next_wake_seconds(bool text_input) const;
  // Blocks until the newest view's final image is published (tests); false on timeout.
  bool wait_render_idle(double timeout_s) const { return !loop_ || loop_->wait_final(timeout_s); }
  // Stops the render loop (and its wake calls) before the shell closes the window; nothing
  // renders after it.
  void shutdown() { loop_.reset(), loader_.set_on_done({}); }

  // [SECTION] Frame log
  // After the shell has put the UI frame on screen: a --frame-log row if it shows a new frame.
  void frame_displayed();
  // Milliseconds since the viewer started (the render loop's clock: the frame log's input and
  // display times are on it).
  double ms_since_start() const;

  // [SECTION] Files: sessions, TFs, renders
  void load_session_file(const std::string& path);
  void save_session_file(const std::string& path);
  void load_tf_file(const std::string& path);
  void save_tf_file(const std::string& path);
  void save_render_png(const std::string& path);
  // The settings the current state would save as a session (volume path absolute).
  Settings current_session() const;

  // [SECTION] Dialogs and messages
  DialogState& dialogs() { return dialogs_; }
  void show_error(const std::string& title, const std::string& text);
  void set_status(const std::string& text);
  // The status line's message, while it is fresh (4 s); else "".
  std::string status_message() const;
  // The shell saves the window at the end of the frame (F12, File > Save window).
  void request_window_shot(const std::string& path) { window_shot_path_ = path; }
  std::string take_window_shot() { return std::exchange(window_shot_path_, std::string()); }
  void request_quit() { quit_ = true; }
  bool quit_requested() const { return quit_; }

  // [SECTION] Scripted --screenshot
  enum class ScriptStep { none, wait, take, failed };
  // Once per displayed frame with --screenshot: take counts complete frames; failed sets exit_code.
  ScriptStep screenshot_step();
  // After the shell saved the window: saves --save-render, prints what the image shows,
  // sets the exit code.
  void finish_screenshot(double ui_scale);
  // -1 while running; else the exit code.
  int exit_code() const { return exit_code_; }

 private:
  void install(LoadedVolume v);
  void apply_session(const Settings& s);
  void rebuild_scene();
  void send_view();
  ViewState make_view();
  // Something the image depends on changed by the user's hand (the frame log's input time).
  void note_input() { last_input_ms_ = ms_since_start(), input_since_send_ = true; }

  ViewerConfig cfg_;
  VolumeLoader loader_;
  std::optional<LoadedVolume> volume_;
  std::optional<Settings> pending_session_;  // applied when its volume has loaded
  bool first_volume_ = true;
  std::string last_load_error_;

  TfEditorModel tf_;
  Arcball arcball_;
  Settings settings_;
  Layout layout_ = Layout::plain;  // resolved from settings_.engine.layout (apply_layout_mode)
  std::array<float, 3> background_;
  float resolution_ = 1.0f;  // render resolution relative to the view's pixels
  GovernorSettings governor_;
  int preset_ = 0;
  uint64_t ram_bytes_ = physical_memory_bytes();
  void apply_layout_mode();
  std::vector<uint64_t> histogram_;
  DataWindow histogram_window_;

  // The snapshot and what it was built from (derived from settings_ and the editor).
  BuiltScene scene_;
  uint64_t scene_tf_revision_ = ~0ull;
  SceneParams scene_built_params_;
  bool scene_dirty_ = true, request_dirty_ = true;
  std::string scene_error_;

  // Requests and the frame on screen.
  uint64_t next_tag_ = 1, submitted_tag_ = 0;
  int sent_w_ = 0, sent_h_ = 0;
  float sent_resolution_ = 0;
  ViewState sent_view_;
  uint64_t shown_serial_ = 0;
  DisplayFrame shown_;
  bool display_dirty_ = false;
  bool sent_this_frame_ = false;  // the UI frame that sends a request is drawn once more
  int view_px_w_ = 0, view_px_h_ = 0;
  bool dragging_view_ = false, widget_held_ = false;
  bool input_since_send_ = false;  // an input since the last view sent
  bool interacting_ = false;       // an interaction was started and not ended
  bool wheel_since_send_ = false;  // a wheel step: input the loop ends itself (no move for kRestMs)

  DialogState dialogs_;
  std::string status_message_;
  Clock::time_point status_message_t_ = Clock::now();
  std::string window_shot_path_;
  bool quit_ = false;

  double last_input_ms_ = -1;
  bool frame_to_log_ = false;
  uint64_t logged_cancelled_ = 0;
  FrameLog frame_log_;

  int complete_frames_ = 0;
  Clock::time_point start_ = Clock::now();
  int exit_code_ = -1;

  std::unique_ptr<RenderLoop> loop_;  // last: stops first, before the state it reads
};

}  // namespace tauview::ui
