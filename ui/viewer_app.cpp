// The viewer's window shell: the GLFW window, ImGui set-up and the frame loop. It lays the
// panels out (viewer_panels.h), shows the controller's frame through FrameDisplay and sleeps
// when nothing changes; everything the viewer knows lives in ViewerController.
// [SECTION] Window and ImGui set-up (fonts, HiDPI, ini persistence)
// [SECTION] Frame loop (layout, display, screenshots, idle throttling)
#include "viewer_app.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <thread>
#include <ctime>

#include "error.h"
#include "frame_display.h"
#include "gl_loader.h"
#include "imgui.h"
#include "imgui_impl_glfw.h"
#include "imgui_impl_opengl3.h"
#include "imgui_internal.h"
#include "io/image_io.h"
#include "viewer_controller.h"
#include "viewer_panels.h"
#include "window_composer.h"

namespace tauview::ui {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
// The UI thread's own CPU time: under llvmpipe the GL draw runs on it (LP_NUM_THREADS=0 below).
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::string glfw_error_text;
void glfw_error(int, const char* text) { glfw_error_text = text ? text : "unknown GLFW error"; }

std::string default_ini_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  std::filesystem::path dir;
  if (xdg && *xdg) dir = std::filesystem::path(xdg) / "tauview";
  else if (home && *home) dir = std::filesystem::path(home) / ".config" / "tauview";
  else return "";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "";
  return (dir / "imgui.ini").string();
}

// Persisted layout: window size, side panel width, histogram scale, the governor's settings
// ([Tauview][Layout] in the ini).
struct WindowLayout {
  int window_w = 1280, window_h = 800;
  float panel_width = 0;  // points; 0 = default
  bool log_histogram = true;
  bool governor = true;
  int target_fps = 30;
};

class ViewerWindow {
 public:
  // The render thread wakes the event loop when it publishes a frame.
  explicit ViewerWindow(const ViewerConfig& cfg) : controller_(cfg, [] { glfwPostEmptyEvent(); }), cfg_(controller_.config()) {}
  int run();
  static void touch(GLFWwindow* w) { static_cast<ViewerWindow*>(glfwGetWindowUserPointer(w))->input_seen_ = true; }

 private:
  void open_window();
  void setup_style(float scale);
  void register_ini_handler();
  void close_window();
  void save_window_png(const std::string& path);
  void frame();
  void wait_for_events();

  ViewerController controller_;
  const ViewerConfig& cfg_;
  PanelState panels_;
  GLFWwindow* window_ = nullptr;
  std::string ini_path_, title_;
  WindowLayout layout_;
  std::unique_ptr<FrameDisplay> display_;  // lives while the GL context does
  std::unique_ptr<WindowComposer> composer_;  // likewise

  // The UI's frame rate for the status line.
  Clock::time_point fps_t0_ = Clock::now();
  int fps_frames_ = 0;
  double ui_seconds_ = 0;
  int activity_frames_ = 3;  // keep drawing a few frames after any input (ImGui settles)
  bool input_seen_ = false;
};

// [SECTION] Window and ImGui set-up (fonts, HiDPI, ini persistence)

void ViewerWindow::open_window() {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland))
    throw Error("cannot open a window: the DISPLAY environment variable is not set (no X server); use "
                "'tauview render' for headless images");
  // Mesa's llvmpipe (no GPU) rasterises on a thread per core by default, competing with the
  // renderer's workers for the same cores: on 2 cores under load a UI frame took 2x the CPU
  // and 2.5x the wall time that way (measured, docs/viewer.md). Rasterise on the UI thread
  // unless the user says otherwise.
  setenv("LP_NUM_THREADS", "0", 0);
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit())
    throw Error("cannot open a window: " + glfw_error_text + " (DISPLAY=" + (display ? display : "") +
                "); use 'tauview render' for headless images");
  // The volume loads while the window, the GL context (llvmpipe's libraries) and ImGui start:
  // on 2 cores the two overlap, and the first image came about 100 ms later when the load
  // waited for them.
  controller_.start();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);

  // ImGui first: the saved window size is in its ini file.
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  register_ini_handler();
  if (!cfg_.no_ini) {
    ini_path_ = cfg_.ini_path ? *cfg_.ini_path : default_ini_path();
    if (!ini_path_.empty() && std::filesystem::exists(ini_path_)) ImGui::LoadIniSettingsFromDisk(ini_path_.c_str());
  }
  io.IniFilename = ini_path_.empty() ? nullptr : ini_path_.c_str();
  // Scripted screenshots ignore the pointer, so a stray hover cannot put a tooltip in them.
  if (cfg_.screenshot) io.ConfigFlags |= ImGuiConfigFlags_NoMouse;
  if (cfg_.window_size) layout_.window_w = (*cfg_.window_size)[0], layout_.window_h = (*cfg_.window_size)[1];
  layout_.window_w = std::clamp(layout_.window_w, 480, 8192);
  layout_.window_h = std::clamp(layout_.window_h, 360, 8192);

  window_ = glfwCreateWindow(layout_.window_w, layout_.window_h, "tauview", nullptr, nullptr);
  if (!window_) {
    ImGui::DestroyContext();
    glfwTerminate();
    throw Error("cannot open a window: no OpenGL 3.3 core context (" + glfw_error_text +
                "); use 'tauview render' for headless images");
  }
  glfwSetWindowUserPointer(window_, this);
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  if (const char* missing = gl::load([](const char* n) { return reinterpret_cast<void*>(glfwGetProcAddress(n)); }))
    throw Error(std::string("cannot open a window: OpenGL function ") + missing + " is missing");
  display_ = std::make_unique<FrameDisplay>();
  composer_ = std::make_unique<WindowComposer>();
  // TAUVIEW_UI_CACHE=0 draws every UI frame whole (to compare); TAUVIEW_UI_CHECK=1 checks
  // each composed frame against a whole redraw (the e2e test).
  if (const char* e = std::getenv("TAUVIEW_UI_CACHE"); e && std::strcmp(e, "0") == 0) composer_->set_enabled(false);
  if (const char* e = std::getenv("TAUVIEW_UI_CHECK"); e && std::strcmp(e, "1") == 0) composer_->set_check(true);
  // Mesa's software drivers keep the back buffer across a swap (they copy it to the window):
  // the window is then its own cache, which saves the blits around the view every frame
  // (docs/viewer.md, "The UI cost"). TAUVIEW_UI_KEEP=0 / 1 overrides the renderer check.
  const char* gl_renderer = reinterpret_cast<const char*>(gl::GetString(GL_RENDERER));
  bool keep = gl_renderer && (std::strstr(gl_renderer, "llvmpipe") || std::strstr(gl_renderer, "softpipe"));
  if (const char* e = std::getenv("TAUVIEW_UI_KEEP"); e && (*e == '0' || *e == '1')) keep = *e == '1';
  composer_->set_window_keeps_pixels(keep);
  if (std::string log = display_->init(); !log.empty()) throw Error("display shaders failed to compile: " + log);

  float xs = 1, ys = 1;
  glfwGetWindowContentScale(window_, &xs, &ys);
  panels_.ui_scale = std::clamp(std::max(xs, ys), 1.0f, 4.0f);
  setup_style(panels_.ui_scale);
  // Installed before ImGui's backend, which chains to them: they only note that input arrived,
  // so an idle viewer draws one frame per timeout instead of settling frames after every wake.
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double, double) { ViewerWindow::touch(w); });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int, int, int) { ViewerWindow::touch(w); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double) { ViewerWindow::touch(w); });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int, int, int, int) { ViewerWindow::touch(w); });
  glfwSetCharCallback(window_, [](GLFWwindow* w, unsigned) { ViewerWindow::touch(w); });
  glfwSetWindowSizeCallback(window_, [](GLFWwindow* w, int, int) { ViewerWindow::touch(w); });
  glfwSetWindowFocusCallback(window_, [](GLFWwindow* w, int) { ViewerWindow::touch(w); });
  glfwSetCursorEnterCallback(window_, [](GLFWwindow* w, int) { ViewerWindow::touch(w); });
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
    auto* self = static_cast<ViewerWindow*>(glfwGetWindowUserPointer(w));
    if (count > 0) self->controller_.start_load(paths[0], RawOptions{});
  });
}

void ViewerWindow::setup_style(float scale) {
  ImGuiIO& io = ImGui::GetIO();
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  ImFontConfig fc;
  fc.OversampleH = 2;
  if (std::filesystem::exists(font)) io.Fonts->AddFontFromFileTTF(font, std::round(15.0f * scale), &fc);
  else {
    fc.SizePixels = std::round(13.0f * scale);
    io.Fonts->AddFontDefault(&fc);
  }
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0;
  s.FrameRounding = 3;
  s.GrabRounding = 3;
  s.PopupRounding = 4;
  s.ScrollbarRounding = 4;
  s.WindowBorderSize = 0;
  s.FramePadding = ImVec2(6, 4);
  s.ItemSpacing = ImVec2(8, 6);
  s.WindowPadding = ImVec2(10, 10);
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.115f, 0.12f, 0.135f, 1);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.09f, 0.095f, 0.105f, 1);
  c[ImGuiCol_Header] = ImVec4(0.20f, 0.25f, 0.32f, 1);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.26f, 0.33f, 0.43f, 1);
  c[ImGuiCol_HeaderActive] = ImVec4(0.30f, 0.38f, 0.50f, 1);
  c[ImGuiCol_FrameBg] = ImVec4(0.17f, 0.18f, 0.20f, 1);
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.22f, 0.24f, 0.27f, 1);
  c[ImGuiCol_SliderGrab] = ImVec4(0.95f, 0.70f, 0.25f, 1);
  c[ImGuiCol_SliderGrabActive] = ImVec4(1.0f, 0.80f, 0.35f, 1);
  c[ImGuiCol_CheckMark] = ImVec4(0.95f, 0.70f, 0.25f, 1);
  c[ImGuiCol_Button] = ImVec4(0.22f, 0.26f, 0.32f, 1);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.30f, 0.36f, 0.45f, 1);
  c[ImGuiCol_PlotHistogram] = ImVec4(0.95f, 0.70f, 0.25f, 1);
  s.ScaleAllSizes(scale);
}

void ViewerWindow::register_ini_handler() {
  ImGuiSettingsHandler h;
  h.TypeName = "Tauview";
  h.TypeHash = ImHashStr("Tauview");
  h.UserData = this;
  h.ReadOpenFn = [](ImGuiContext*, ImGuiSettingsHandler*, const char* name) -> void* {
    return std::strcmp(name, "Layout") == 0 ? reinterpret_cast<void*>(1) : nullptr;
  };
  h.ReadLineFn = [](ImGuiContext*, ImGuiSettingsHandler* handler, void*, const char* line) {
    WindowLayout& l = static_cast<ViewerWindow*>(handler->UserData)->layout_;
    int a = 0, b = 0;
    float f = 0;
    if (std::sscanf(line, "WindowSize=%d,%d", &a, &b) == 2) l.window_w = a, l.window_h = b;
    else if (std::sscanf(line, "PanelWidth=%f", &f) == 1) l.panel_width = f;
    else if (std::sscanf(line, "LogHistogram=%d", &a) == 1) l.log_histogram = a != 0;
    else if (std::sscanf(line, "Governor=%d", &a) == 1) l.governor = a != 0;
    else if (std::sscanf(line, "TargetFps=%d", &a) == 1) l.target_fps = a;
  };
  h.WriteAllFn = [](ImGuiContext*, ImGuiSettingsHandler* handler, ImGuiTextBuffer* out) {
    auto* self = static_cast<ViewerWindow*>(handler->UserData);
    WindowLayout& l = self->layout_;
    if (self->window_) glfwGetWindowSize(self->window_, &l.window_w, &l.window_h);
    l.log_histogram = self->panels_.tf_view.log_histogram;
    l.governor = self->controller_.governor().enabled;
    l.target_fps = int(self->controller_.governor().target_fps);
    out->appendf("[Tauview][Layout]\nWindowSize=%d,%d\nPanelWidth=%.0f\nLogHistogram=%d\nGovernor=%d\nTargetFps=%d\n\n",
                 l.window_w, l.window_h, l.panel_width, l.log_histogram ? 1 : 0, l.governor ? 1 : 0, l.target_fps);
  };
  ImGui::GetCurrentContext()->SettingsHandlers.push_back(h);
}

void ViewerWindow::close_window() {
  // The render thread posts events to the window: stop it before GLFW goes away.
  controller_.shutdown();
  if (!window_) return;
  if (ImGui::GetIO().IniFilename) ImGui::SaveIniSettingsToDisk(ImGui::GetIO().IniFilename);
  ImGui::GetIO().IniFilename = nullptr;  // saved above, with the window still there to measure
  display_.reset();
  composer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  window_ = nullptr;
  glfwTerminate();
}


void ViewerWindow::save_window_png(const std::string& path) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<uint8_t> px(size_t(w) * h * 3);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  Image8 img{w, h, 3, std::vector<uint8_t>(px.size())};
  // glReadPixels row 0 is the bottom of the window; PNG row 0 is the top.
  for (int y = 0; y < h; ++y) std::memcpy(&img.pixels[size_t(y) * w * 3], &px[size_t(h - 1 - y) * w * 3], size_t(w) * 3);
  write_png(path, img);
}

// [SECTION] Frame loop (layout, display, screenshots, idle throttling)

void ViewerWindow::frame() {
  const double cpu0 = thread_cpu_seconds();
  ViewerController& c = controller_;
  c.poll();
  if (c.quit_requested()) glfwSetWindowShouldClose(window_, GLFW_TRUE);
  if (std::string t = c.volume() ? c.title() : "tauview"; t != title_) glfwSetWindowTitle(window_, t.c_str()), title_ = t;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  handle_shortcuts(c, panels_);
  draw_menu_bar(c, panels_);

  // Layout: menu bar, view | splitter | side panel, status line. Fixed panels (no docking in
  // ImGui 1.86); the panel width is dragged on the splitter and saved in the ini.
  const float s = panels_.ui_scale;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float menu_h = ImGui::GetFrameHeight();
  const float status_h = ImGui::GetTextLineHeight() + 6 * s;
  if (layout_.panel_width <= 0) layout_.panel_width = 400 * s;
  layout_.panel_width = std::clamp(layout_.panel_width, 260 * s, std::max(260 * s, vp->Size.x * 0.6f));
  const float split_w = 5 * s;
  const float body_h = std::max(1.0f, vp->Size.y - menu_h - status_h);
  const float view_w = std::max(1.0f, vp->Size.x - layout_.panel_width - split_w);
  const ImTextureID texture = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(display_->texture()));
  // draw_view covers the whole view with the opaque image (blending off) when it has a frame.
  const bool view_opaque = display_->texture() && c.shown().frame;
  draw_view(c, panels_, ImVec2(vp->Pos.x, vp->Pos.y + menu_h), ImVec2(view_w, body_h), texture,
            [](const ImDrawList*, const ImDrawCmd*) { gl::Disable(GL_BLEND); });

  // Splitter.
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + view_w, vp->Pos.y + menu_h));
  ImGui::SetNextWindowSize(ImVec2(split_w, body_h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  // Windows are at least WindowMinSize wide: without this the splitter would cover the panel's edge.
  ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1, 1));
  ImGui::Begin("##split", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::InvisibleButton("##splitter", ImVec2(split_w, body_h));
  if (ImGui::IsItemHovered() || ImGui::IsItemActive()) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  if (ImGui::IsItemActive()) layout_.panel_width -= ImGui::GetIO().MouseDelta.x, ImGui::MarkIniSettingsDirty();
  ImGui::GetWindowDrawList()->AddRectFilled(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(),
                                            ImGui::IsItemActive() ? IM_COL32(240, 180, 60, 255) : IM_COL32(40, 44, 52, 255));
  ImGui::End();
  ImGui::PopStyleVar(2);

  draw_side_panel(c, panels_, ImVec2(vp->Pos.x + view_w + split_w, vp->Pos.y + menu_h), ImVec2(layout_.panel_width, body_h));
  draw_status(c, panels_, ImVec2(vp->Pos.x, vp->Pos.y + vp->Size.y - status_h), ImVec2(vp->Size.x, status_h));
  draw_dialogs(c);

  // The edit of this frame becomes the next snapshot and view (an interaction while a widget
  // or the view is held); a new frame is uploaded.
  c.set_widget_held(ImGui::IsAnyItemActive());
  c.update();
  const bool display_changed = c.take_display_change();
  if (display_changed) {
    // The 8-bit frame is composited and magnified to the view's size on the CPU: under llvmpipe
    // that costs less than the GPU composite and a bilinear quad over the whole view did
    // (docs/viewer.md, "The UI cost"). The float frame (no 8-bit copy) takes the GPU path.
    if (c.shown().frame8) display_->show_view(*c.shown().frame8, c.background(), c.view_width(), c.view_height());
    else display_->show(*c.shown().frame, c.background());
    // One texel per pixel needs no filtering (llvmpipe's cheapest path); a reduced frame is
    // magnified smoothly.
    display_->set_smooth(display_->width() != c.view_width() || display_->height() != c.view_height());
  }

  ImGui::Render();
  // While the view is dragged, the pointer's moves wake the UI up to 60 times a second, but only
  // a new rendered frame changes what the window shows: a UI frame drawn without one cost the
  // renderer's cores llvmpipe's rasterising for nothing (measured under Xvfb: during a drag the
  // UI thread used 2x the CPU of the render threads). The input is still taken (the ImGui frame
  // above); only the GL draw and the swap are skipped.
  if (c.dragging() && !display_changed && !cfg_.screenshot) {
    ui_seconds_ += thread_cpu_seconds() - cpu0;  // counted in the next drawn frame's cost
    return;
  }
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(window_, &fbw, &fbh);
  // Only the view and the lists that changed are rasterised (window_composer.h): a new
  // rendered frame during a drag no longer redraws the side panel.
  composer_->draw(*ImGui::GetDrawData(), "##view", view_opaque, c.background(), fbw, fbh, display_changed);

  // Window screenshots read the back buffer now, before the swap.
  if (std::string path = c.take_window_shot(); !path.empty()) {
    try {
      save_window_png(path);
      c.set_status("Saved window " + path);
    } catch (const std::exception& e) {
      c.show_error("Could not save the window", e.what());
    }
  }
  if (c.screenshot_step() == ViewerController::ScriptStep::take) {
    save_window_png(*cfg_.screenshot);
    c.finish_screenshot(double(panels_.ui_scale));
  }
  glfwSwapBuffers(window_);
  c.frame_displayed();

  // The UI's own figures for the status line, over half a second: frames drawn, and the UI
  // thread's CPU time per drawn frame, with the undrawn frames' share (under llvmpipe the GL
  // draw runs on this thread, on the same two cores as the renderer).
  ++fps_frames_;
  ui_seconds_ += thread_cpu_seconds() - cpu0;
  if (double dt = seconds_since(fps_t0_); dt >= 0.5) {
    panels_.ui_fps = fps_frames_ / dt, panels_.ui_ms = 1000 * ui_seconds_ / fps_frames_;
    fps_frames_ = 0, ui_seconds_ = 0, fps_t0_ = Clock::now();
  }
}

void ViewerWindow::wait_for_events() {
  // Without a GPU every UI frame (ImGui, llvmpipe's rasteriser, the swap) takes the cores the
  // renderer needs: draw only when something changed. Input wakes the loop, and so does the
  // render thread when it publishes a frame (glfwPostEmptyEvent), so a frame in flight needs no
  // polling. No vsync under Xvfb or some drivers: at most ~60 UI frames per second.
  static Clock::time_point last = Clock::now();
  const double min_period = 1.0 / 60;
  if (double spent = seconds_since(last); spent < min_period)
    std::this_thread::sleep_for(std::chrono::duration<double>(min_period - spent));
  // --screenshot counts --frames drawn frames once the image is complete; before that it waits
  // like the interactive viewer (drawing at 60 fps meanwhile took 30-40% of a core from the
  // first view's render: the lit knot's status line showed 236 ms against 186 without).
  const bool counting = cfg_.screenshot && controller_.frame_complete();
  const bool redraw = controller_.needs_redraw() || counting || activity_frames_ > 0;
  input_seen_ = false;
  if (redraw) glfwPollEvents();
  else glfwWaitEventsTimeout(controller_.next_wake_seconds(ImGui::GetIO().WantTextInput));
  if (input_seen_) activity_frames_ = 3;  // hover, popups and animations settle over a few frames
  else if (activity_frames_ > 0) --activity_frames_;
  last = Clock::now();
}

int ViewerWindow::run() {
  open_window();
  panels_.tf_view.log_histogram = layout_.log_histogram;
  GovernorSettings g = controller_.governor();
  g.enabled = layout_.governor;
  if (layout_.target_fps == 15 || layout_.target_fps == 30 || layout_.target_fps == 60) g.target_fps = layout_.target_fps;
  controller_.set_governor(g);
  while (!glfwWindowShouldClose(window_) && controller_.exit_code() < 0) {
    frame();
    wait_for_events();
  }
  close_window();
  return controller_.exit_code() < 0 ? 0 : controller_.exit_code();
}

}  // namespace

int run_viewer(const ViewerConfig& config) {
  ViewerWindow v(config);
  return v.run();
}

}  // namespace tauview::ui
