// [SECTION] Volume and load state
// [SECTION] Edits: presets, camera, pointer input
// [SECTION] Snapshot and requests
// [SECTION] Frame log
// [SECTION] Files: sessions, TFs, renders
// [SECTION] Dialogs, messages, scripted screenshots
#include "viewer_controller.h"

#include <algorithm>
#include <filesystem>

#include "builtin_look.h"
#include "io/image_io.h"
#include "io/paraview_tf.h"
#include "render_settings.h"
#include "tf_file.h"
#include "tf_presets.h"

namespace tauview::ui {

namespace {

double seconds_since(ViewerController::Clock::time_point t) {
  return std::chrono::duration<double>(ViewerController::Clock::now() - t).count();
}

}  // namespace

ViewerController::ViewerController(const ViewerConfig& cfg, std::function<void()> wake)
    : cfg_(cfg),
      settings_(cfg.settings),
      background_(cfg.background),
      loop_(std::make_unique<RenderLoop>(wake, RenderFn{}, kViewerRenderNice)) {
  loader_.set_on_done(std::move(wake));
  const Settings& s = cfg_.settings;
  if (s.camera.orientation) {
    const auto& q = *s.camera.orientation;
    arcball_.set_home(Quat{q[0], q[1], q[2], q[3]}, s.camera.orbit);
  } else {
    arcball_.set_orbit(s.camera.orbit);
  }
  governor_.target_fps = s.target_fps;
  loop_->set_governor(governor_);
  dialogs_.volume_path.set(s.volume);
  dialogs_.tf_path.set("transfer_function.json");
  dialogs_.session_path.set("session.json");
  dialogs_.render_path.set("render.png");
  dialogs_.window_path.set("window.png");
  if (cfg_.frame_log) frame_log_.open(*cfg_.frame_log);
  apply_layout_mode();
}

// The render loop reads only its views' snapshots, but it calls `wake`, which may reach
// the shell: stop it first.
ViewerController::~ViewerController() { loop_.reset(); }

// [SECTION] Volume and load state

void ViewerController::start() {
  const Settings& s = cfg_.settings;
  start_load(s.volume.empty() ? std::string("builtin:") + kDefaultBuiltin : s.volume, s.raw);
}

bool ViewerController::start_load(const std::string& spec, const RawOptions& raw) {
  if (loader_.loading()) {
    show_error("Busy", "A volume is still loading: " + loader_.spec());
    return false;
  }
  loader_.start(spec, raw);
  return true;
}

void ViewerController::poll() {
  auto r = loader_.take();
  if (!r) return;
  if (r->volume) {
    last_load_error_.clear();
    install(std::move(*r->volume));
    return;
  }
  last_load_error_ = r->error;
  pending_session_.reset();  // a session whose volume failed is not applied to the next volume
  if (cfg_.screenshot) {
    // Scripts want a failure they can see, not a window with an error in it.
    std::fprintf(stderr, "tauview: %s\n", r->error.c_str());
    exit_code_ = 1;
    return;
  }
  show_error("Could not open the volume", r->error + (volume_ ? "\nThe previous volume stays open." : ""));
  if (!volume_) start_load(std::string("builtin:") + kDefaultBuiltin, {});
}

void ViewerController::install(LoadedVolume v) {
  // --range is for the volume named on the command line; later volumes get their own window.
  const Settings& s = cfg_.settings;
  DataWindow w = first_volume_ && s.scene.window ? *s.scene.window : v.window;
  if (first_volume_) {
    TransferFunction tf = s.tf ? *s.tf : v.default_tf;
    if (s.tf_path) {
      try {
        tf = load_any_tf(*s.tf_path, &v.volume->volume());
      } catch (const std::exception& e) {
        show_error("Could not load the transfer function", e.what());
      }
    }
    tf_.set_tf(tf, w, false);
    tf_.set_threshold(s.scene.threshold, false);
    first_volume_ = false;
  } else if (pending_session_) {
    // The session's settings arrive with its volume.
  } else {
    // A new volume gets its own default TF (undoable, like any edit).
    tf_.set_tf(v.default_tf, w);
    tf_.set_threshold(std::nullopt, false);
    arcball_.reset();
  }
  // A built-in designed to be lit (builtin:knot, the first view) turns shading on; a session
  // applied below sets its own.
  if (auto look = builtin_look(v.volume->volume()); look && look->shade) settings_.shading.on = true;
  volume_ = std::move(v);
  apply_layout_mode();
  histogram_ = volume_->histogram, histogram_window_ = volume_->window;
  if (pending_session_) {
    apply_session(*pending_session_);
    pending_session_.reset();
  }
  scene_dirty_ = true;
}

std::string ViewerController::title() const {
  std::string name = volume_ ? volume_->volume->volume().name : "";
  if (name.empty() && volume_) name = volume_->spec;
  return "tauview \xE2\x80\x94 " + name;
}

const std::vector<uint64_t>& ViewerController::histogram() {
  const DataWindow w = tf_.window();
  if (volume_ && (w.lo != histogram_window_.lo || w.hi != histogram_window_.hi)) {
    histogram_ = window_histogram(volume_->volume->volume(), w);
    histogram_window_ = w;
  }
  return histogram_;
}

// [SECTION] Edits: presets, camera, pointer input

void ViewerController::apply_preset(int index) {
  if (!volume_) return;
  preset_ = index;
  apply_tf_preset(tf_, index, volume_->default_tf);
  // The CT presets carry lighting, as Slicer's do (tf_presets.h).
  if (apply_preset_lighting(settings_.shading, index)) request_dirty_ = true;
}

LayoutMode ViewerController::layout_mode() const {
  const std::optional<Layout>& l = settings_.engine.layout;
  if (!l) return LayoutMode::automatic;
  return *l == Layout::redundant ? LayoutMode::redundant : LayoutMode::plain;
}

void ViewerController::set_layout_mode(LayoutMode m) {
  if (m == LayoutMode::automatic) settings_.engine.layout.reset();
  else settings_.engine.layout = m == LayoutMode::redundant ? Layout::redundant : Layout::plain;
  apply_layout_mode();
}

void ViewerController::apply_layout_mode() {
  const Layout before = layout_;
  const LayoutMode mode = layout_mode();
  if (volume_) {
    const PreparedVolume& pv = *volume_->volume;
    layout_ = choose_layout(mode, pv.plain_bytes(), pv.redundant_bytes(), ram_bytes_);
  } else if (mode != LayoutMode::automatic) {
    layout_ = mode == LayoutMode::redundant ? Layout::redundant : Layout::plain;
  }
  if (layout_ != before) request_dirty_ = true;
}

RenderOptions ViewerController::render_options() const {
  RenderOptions o = render_options_for(settings_);
  o.layout = layout_;
  o.method = scene_built_params_.method;
  o.nominal = false;  // the viewer shows no nominal sample count
  return o;
}

void ViewerController::reset_view() { arcball_.reset(), request_dirty_ = true, note_input(); }

void ViewerController::toggle_ortho() { arcball_.ortho = !arcball_.ortho, request_dirty_ = true, note_input(); }

void ViewerController::set_view_size(int w, int h) { view_px_w_ = w, view_px_h_ = h; }

void ViewerController::set_governor(const GovernorSettings& g) {
  governor_ = g;
  settings_.target_fps = g.target_fps;
  if (loop_) loop_->set_governor(g);
}

void ViewerController::rotate(double x0, double y0, double x1, double y1) {
  arcball_.drag(x0, y0, x1, y1);
  dragging_view_ = true, request_dirty_ = true;
  note_input();
}

void ViewerController::pan(double dx, double dy) {
  arcball_.pan(dx, dy);
  dragging_view_ = true, request_dirty_ = true;
  note_input();
}

void ViewerController::zoom(double wheel_steps) {
  arcball_.zoom_by(wheel_steps), request_dirty_ = true, wheel_since_send_ = true;
  note_input();
}

void ViewerController::end_drag() { dragging_view_ = false; }

// [SECTION] Snapshot and requests

void ViewerController::rebuild_scene() {
  if (!volume_) return;
  // The editor's threshold and window are the settings' (a window equal to the volume's is its
  // default: unset).
  SceneSettings& sc = settings_.scene;
  sc.threshold = tf_.threshold();
  const DataWindow dw = tf_.window();
  if (dw == volume_->window) sc.window.reset();
  else sc.window = dw;
  const SceneParams want = scene_params_for(settings_, tf_);
  const bool params_changed = want.method != scene_built_params_.method || want.step != scene_built_params_.step ||
                              want.threshold != scene_built_params_.threshold ||
                              want.table_size != scene_built_params_.table_size || want.shade != scene_built_params_.shade;
  if (!scene_dirty_ && !params_changed && scene_tf_revision_ == tf_.revision()) return;
  if (!scene_dirty_) note_input();  // an edit (a new volume is not one)
  try {
    // An edit while a widget is held (a TF point, a slider) is baked at the governed frames'
    // step: they render it as it is, and the loop bakes the view's own step once, for the final
    // image (the edit's own-step tables and the loop's re-bake per edit went unused).
    scene_ = build_scene(volume_->volume, tf_.to_tf(), want, widget_held_ && loop_ ? loop_->step_factor_hint() : 1.0);
    scene_error_.clear();
  } catch (const std::exception& e) {
    scene_error_ = e.what();
  }
  scene_built_params_ = want;
  scene_tf_revision_ = tf_.revision();
  scene_dirty_ = false;
  request_dirty_ = true;
}

ViewState ViewerController::make_view() {
  ViewState v;
  v.scene = scene_.scene;
  v.scene_factor = scene_.step_factor, v.base_step = scene_.base_step;
  v.camera = arcball_.camera(volume_->volume->volume().bounding_radius());
  v.options = render_options();
  v.view_w = view_px_w_, v.view_h = view_px_h_;
  v.resolution = resolution_;
  v.tag = next_tag_++;
  return v;
}

void ViewerController::send_view() {
  if (!loop_ || !scene_.scene || view_px_w_ <= 0 || view_px_h_ <= 0) return;
  const bool held = dragging_view_ || widget_held_;
  const bool changed = request_dirty_ || view_px_w_ != sent_w_ || view_px_h_ != sent_h_ || resolution_ != sent_resolution_;
  if (!changed) {
    // The drag or the widget was let go with nothing new to show: the interaction ends on the
    // view already sent, and the loop refines it.
    if (interacting_ && !held) loop_->interact(InputPhase::end, sent_view_, ms_since_start()), interacting_ = false;
    return;
  }
  sent_view_ = make_view();
  if (input_since_send_ && (held || wheel_since_send_)) {
    loop_->interact(interacting_ ? InputPhase::move : InputPhase::start, sent_view_, last_input_ms_);
    // A wheel step needs no end: the loop takes a pause in input as the release.
    interacting_ = held;
  } else if (interacting_) {
    loop_->interact(InputPhase::end, sent_view_, input_since_send_ ? last_input_ms_ : ms_since_start());
    interacting_ = false;
  } else {
    loop_->set_view(sent_view_);
  }
  submitted_tag_ = sent_view_.tag;
  sent_w_ = view_px_w_, sent_h_ = view_px_h_, sent_resolution_ = resolution_;
  request_dirty_ = false, input_since_send_ = false, wheel_since_send_ = false;
}

void ViewerController::update() {
  apply_layout_mode();  // the panel may have set the settings' layout
  rebuild_scene();
  const uint64_t before = submitted_tag_;
  const bool was_interacting = interacting_;
  send_view();
  sent_this_frame_ = submitted_tag_ != before || was_interacting != interacting_;
  if (!loop_) return;
  DisplayFrame p = loop_->latest();
  if (p.serial != shown_serial_ || !shown_.frame) {
    if (p.frame && (p.frame != shown_.frame || shown_serial_ == 0)) display_dirty_ = true;
    // A new publication is a new displayed frame even when its image is the one on screen (a
    // governed frame at full quality republished as final).
    if (p.frame) frame_to_log_ = true;
    shown_ = std::move(p);
    shown_serial_ = shown_.serial;
  }
}

bool ViewerController::take_display_change() { return std::exchange(display_dirty_, false) && shown_.frame; }

bool ViewerController::frame_complete() const {
  return volume_ && !loader_.loading() && shown_.frame && shown_.tag == submitted_tag_ && shown_.pass == Pass::final &&
         !render_busy() && !request_dirty_;
}

bool ViewerController::needs_redraw() const {
  return request_dirty_ || display_dirty_ || sent_this_frame_ || (interacting_ && !dragging_view_ && !widget_held_);
}

double ViewerController::next_wake_seconds(bool text_input) const {
  double t = 10;
  if (loader_.loading()) t = std::min(t, 0.1);
  if (!status_message_.empty()) {
    const double left = 4 - seconds_since(status_message_t_);
    if (left > 0) t = std::min(t, left + 0.01);
  }
  if (text_input) t = std::min(t, 0.5);
  return t;
}

// [SECTION] Frame log

double ViewerController::ms_since_start() const {
  return loop_ ? loop_->now_ms() : std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
}

void ViewerController::frame_displayed() {
  if (!std::exchange(frame_to_log_, false) || !frame_log_.is_open() || !shown_.frame) return;
  FrameLogRow row;
  row.t_ms = ms_since_start();
  if (shown_.input_t_ms >= 0) row.input_t_ms = shown_.input_t_ms;
  row.render_ms = shown_.render_ms;
  row.scale = shown_.scale;
  row.step = shown_.step;
  row.pass = pass_name(shown_.pass);
  // Counted by the loop, so renders cancelled behind frames never displayed are counted too.
  const uint64_t cancelled = loop_ ? loop_->cancelled_count() : logged_cancelled_;
  row.cancelled = cancelled - logged_cancelled_;
  logged_cancelled_ = cancelled;
  frame_log_.write(row);
}

// [SECTION] Files: sessions, TFs, renders

void ViewerController::apply_session(const Settings& s) {
  const SceneSettings& sc = s.scene;
  DataWindow w = sc.window ? *sc.window : volume_->window;
  TransferFunction tf = s.tf ? *s.tf : volume_->default_tf;
  if (s.tf_path) {
    try {
      tf = load_any_tf(*s.tf_path, &volume_->volume->volume());
    } catch (const std::exception& e) {
      show_error("Could not load the session's transfer function", e.what());
    }
  }
  tf_.set_tf(tf, w);
  tf_.set_threshold(sc.threshold, false);
  settings_.scene.method = sc.method;
  settings_.scene.step = sc.step;
  settings_.scene.table_size = sc.table_size;
  settings_.engine.ert = s.engine.ert;
  settings_.engine.ess = s.engine.ess;
  settings_.shading = s.shading;
  const OrbitParams& framing = s.camera.orbit;
  if (s.camera.orientation) {
    const auto& q = *s.camera.orientation;
    arcball_.set_home(Quat{q[0], q[1], q[2], q[3]}, framing);
  } else {
    arcball_.set_orbit(framing);
  }
  request_dirty_ = true;
}

void ViewerController::load_session_file(const std::string& path) {
  try {
    Settings s = load_session(path);
    if (!start_load(s.volume, s.raw)) return;
    pending_session_ = s;
    set_status("Loading session " + path);
  } catch (const std::exception& e) {
    show_error("Could not load the session", e.what());
  }
}

Settings ViewerController::current_session() const {
  if (!volume_) return Settings{};
  // The live settings, with the parts their owners keep: the volume, the editor's TF, threshold
  // and window, the arcball's camera.
  Settings s = settings_;
  s.volume = volume_->spec;
  // Sessions resolve relative paths against their own folder: store the volume's absolute path.
  if (s.volume.rfind("builtin:", 0) != 0) s.volume = std::filesystem::absolute(s.volume).string();
  s.raw = volume_->raw;
  s.tf_path.reset();
  s.tf = tf_.to_tf();
  s.camera = CameraSettings{};
  const Arcball& a = arcball_;
  s.camera.orientation = std::array<double, 4>{a.orientation.w, a.orientation.x, a.orientation.y, a.orientation.z};
  OrbitParams& o = s.camera.orbit;
  o.zoom = a.zoom, o.fov_deg = a.fov_deg, o.ortho = a.ortho, o.pan_x = a.pan_x, o.pan_y = a.pan_y;
  SceneSettings& sc = s.scene;
  sc.threshold = tf_.threshold();
  const DataWindow dw = tf_.window();
  if (dw == volume_->window) sc.window.reset();
  else sc.window = dw;
  s.target_fps = governor_.target_fps;
  return s;
}

void ViewerController::save_session_file(const std::string& path) {
  if (!volume_) return show_error("Nothing to save", "No volume is open.");
  try {
    save_session(current_session(), path);
    set_status("Saved session " + path);
  } catch (const std::exception& e) {
    show_error("Could not save the session", e.what());
  }
}

void ViewerController::load_tf_file(const std::string& path) {
  const std::string error = load_tf_into(tf_, path, volume_ ? &volume_->volume->volume() : nullptr);
  if (!error.empty()) return show_error("Could not load the transfer function", error);
  set_status("Loaded " + path);
}

void ViewerController::save_tf_file(const std::string& path) {
  try {
    save_tf(tf_.to_tf(), path);
    set_status("Saved " + path);
  } catch (const std::exception& e) {
    show_error("Could not save the transfer function", e.what());
  }
}

void ViewerController::save_render_png(const std::string& path) {
  if (!shown_.frame) return show_error("Nothing to save", "No frame has been rendered yet.");
  try {
    write_png(path, to_8bit(composite(*shown_.frame, background_)));
    set_status("Saved render " + path);
  } catch (const std::exception& e) {
    show_error("Could not save the render", e.what());
  }
}

// [SECTION] Dialogs, messages, scripted screenshots

void ViewerController::show_error(const std::string& title, const std::string& text) {
  dialogs_.error_title = title, dialogs_.error_text = text, dialogs_.error_pending = true;
}

void ViewerController::set_status(const std::string& text) { status_message_ = text, status_message_t_ = Clock::now(); }

std::string ViewerController::status_message() const {
  return seconds_since(status_message_t_) < 4 ? status_message_ : std::string();
}

ViewerController::ScriptStep ViewerController::screenshot_step() {
  if (!cfg_.screenshot || exit_code_ >= 0) return ScriptStep::none;
  if (volume_ && !loader_.loading() && !scene_error_.empty()) {
    // A scene the renderer rejects (e.g. preint-full with a large table) never completes.
    std::fprintf(stderr, "tauview: %s\n", scene_error_.c_str());
    exit_code_ = 1;
    return ScriptStep::failed;
  }
  complete_frames_ = frame_complete() ? complete_frames_ + 1 : 0;
  if (complete_frames_ >= std::max(1, cfg_.frames)) return ScriptStep::take;
  if (seconds_since(start_) > 300) {
    std::fprintf(stderr, "tauview: --screenshot: no complete frame after 300 s\n");
    exit_code_ = 1;
    return ScriptStep::failed;
  }
  return ScriptStep::wait;
}

void ViewerController::finish_screenshot(double ui_scale) {
  if (cfg_.render_screenshot) write_png(*cfg_.render_screenshot, to_8bit(composite(*shown_.frame, background_)));
  exit_code_ = shown_.error.empty() ? 0 : 1;
  if (!shown_.error.empty()) std::fprintf(stderr, "tauview: %s\n", shown_.error.c_str());
  // What the saved image shows, from the scene that was rendered (scripts and tests read it).
  const BakedTables& t = *scene_.scene->tables;
  std::printf("screenshot %s: volume %s, render %dx%d, method %s, step %g, table %d, window %g..%g, isa %s, "
              "ui scale %g\n",
              cfg_.screenshot->c_str(), volume_->spec.c_str(), shown_.frame->width, shown_.frame->height,
              method_name(scene_built_params_.method), double(t.step), t.size, t.window.lo, t.window.hi,
              isa_name(shown_.stats.isa), ui_scale);
  std::fflush(stdout);
}

}  // namespace tauview::ui
