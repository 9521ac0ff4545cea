// The viewer's menu bar, keyboard shortcuts and dialogs: they set the controller's dialog
// requests and call its file and edit methods.
// [SECTION] Menu bar
// [SECTION] Shortcuts
// [SECTION] Dialogs (path modals, open volume, error, shortcut list, about)
#include <GLFW/glfw3.h>

#include <cstdio>
#include <string>

#include "gl_loader.h"
#include "thread_pool.h"
#include "tf_presets.h"
#include "viewer_panels.h"

namespace tauview::ui {

// [SECTION] Menu bar

void draw_menu_bar(ViewerController& c, PanelState& p) {
  DialogState& d = c.dialogs();
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open volume...", "Ctrl+O")) d.open_volume = true;
    if (ImGui::BeginMenu("Built-in volumes")) {
      for (auto& n : builtin_names())
        if (ImGui::MenuItem(n.c_str())) c.start_load("builtin:" + n, {});
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Load session...")) d.session_load = true;
    if (ImGui::MenuItem("Save session...", nullptr, false, c.volume().has_value())) d.session_save = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Load transfer function...")) d.tf_load = true;
    if (ImGui::MenuItem("Save transfer function...", "Ctrl+S")) d.tf_save = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Save render as PNG...", "Ctrl+P")) d.render_save = true;
    if (ImGui::MenuItem("Save window as PNG...", "F12")) d.window_save = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) c.request_quit();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, c.tf().can_undo())) c.tf().undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, c.tf().can_redo())) c.tf().redo();
    ImGui::Separator();
    int count = 0;
    const char* const* names = tf_preset_names(count);
    if (ImGui::BeginMenu("Preset", c.volume().has_value())) {
      for (int i = 0; i < count; ++i)
        if (ImGui::MenuItem(names[i])) {
          c.apply_preset(i);
        }
      ImGui::EndMenu();
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Reset view", "R")) c.reset_view();
    if (ImGui::MenuItem("Orthographic", "O", c.arcball().ortho)) c.toggle_ortho();
    ImGui::MenuItem("Log-scale histogram", "L", &p.tf_view.log_histogram);
    // The frame-time governor: while interacting, the render scale (then the sample distance)
    // adapts to keep the target frame rate; off, every frame is full quality.
    GovernorSettings g = c.governor();
    if (ImGui::MenuItem("Adaptive quality while interacting", nullptr, g.enabled)) g.enabled = !g.enabled, c.set_governor(g);
    if (ImGui::BeginMenu("Target frame rate", g.enabled)) {
      for (int fps : {15, 30, 60})
        if (ImGui::MenuItem((std::to_string(fps) + " fps").c_str(), nullptr, g.target_fps == fps))
          g.target_fps = fps, c.set_governor(g);
      ImGui::EndMenu();
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keyboard and mouse", "F1")) d.shortcuts = true;
    if (ImGui::MenuItem("About tauview")) d.about = true;
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

// [SECTION] Shortcuts

void handle_shortcuts(ViewerController& c, PanelState& p) {
  DialogState& d = c.dialogs();
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) shift ? (void)c.tf().redo() : (void)c.tf().undo();
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) c.tf().redo();
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) d.open_volume = true;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) d.tf_save = true;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_P, false)) d.render_save = true;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) c.request_quit();
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) d.shortcuts = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) {
    char name[64];
    std::snprintf(name, sizeof name, "tauview_window_%03d.png", ++p.screenshot_counter);
    c.request_window_shot(name);
  }
  if (!ctrl && !io.WantCaptureKeyboard) {
    if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) c.reset_view();
    if (ImGui::IsKeyPressed(GLFW_KEY_O, false)) c.toggle_ortho();
    if (ImGui::IsKeyPressed(GLFW_KEY_L, false)) p.tf_view.log_histogram = !p.tf_view.log_histogram;
    if (ImGui::IsKeyPressed(GLFW_KEY_DELETE, false) && c.tf().selection().index >= 0)
      c.tf().remove_point(c.tf().selection().channel, c.tf().selection().index);
    for (int k = 0; k < kChannelCount; ++k)
      if (ImGui::IsKeyPressed(GLFW_KEY_1 + k, false)) p.tf_view.active = Channel(k);
  }
}

// [SECTION] Dialogs (path modals, open volume, error, shortcut list, about)

namespace {

// A modal asking for a path; returns true when confirmed.
bool path_dialog(const char* title, bool& open_request, PathField& field, const char* button, const char* hint) {
  if (open_request) ImGui::OpenPopup(title), open_request = false;
  bool ok = false;
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 34, 0), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    ImGui::TextDisabled("%s", hint);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    ImGui::SetNextItemWidth(-1);
    bool enter = ImGui::InputText("##path", field.text, sizeof field.text, ImGuiInputTextFlags_EnterReturnsTrue);
    if (ImGui::Button(button) || enter) ok = field.text[0] != 0, ImGui::CloseCurrentPopup();
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  return ok;
}

}  // namespace

void draw_dialogs(ViewerController& c) {
  DialogState& d = c.dialogs();
  // Open volume: path + raw options (raw files named NAME_XxYxZ_TYPE.raw need none).
  if (d.open_volume) ImGui::OpenPopup("Open volume"), d.open_volume = false;
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 36, 0), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal("Open volume", nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    ImGui::TextDisabled("A file (raw, .gz, or any format this build reads) or builtin:NAME.\n"
                        "Raw files named like bonsai_256x256x256_uint8.raw need no options.");
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    ImGui::SetNextItemWidth(-1);
    bool enter = ImGui::InputText("##volpath", d.volume_path.text, sizeof d.volume_path.text,
                                  ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
    ImGui::InputInt3("raw dims (0: from name)", d.raw_dims);
    const char* types[] = {"uint8", "uint16", "int16", "float32"};
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
    ImGui::Combo("raw type", &d.raw_type, types, 4);
    ImGui::Separator();
    ImGui::TextUnformatted("Built-in:");
    for (auto& n : builtin_names()) {
      ImGui::SameLine();
      if (ImGui::SmallButton(n.c_str())) d.volume_path.set("builtin:" + n);
    }
    if (ImGui::Button("Open") || enter) {
      RawOptions raw;
      if (d.raw_dims[0] > 0 && d.raw_dims[1] > 0 && d.raw_dims[2] > 0) {
        raw.dims = std::array<int64_t, 3>{d.raw_dims[0], d.raw_dims[1], d.raw_dims[2]};
        raw.type = parse_sample_type(types[d.raw_type]);
      }
      if (d.volume_path.text[0]) c.start_load(d.volume_path.get(), raw);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (path_dialog("Load session", d.session_load, d.session_path, "Load",
                  "A session file: volume, TF, camera and render settings."))
    c.load_session_file(d.session_path.get());
  if (path_dialog("Save session", d.session_save, d.session_path, "Save",
                  "Saves the volume path, TF, camera and render settings as JSON."))
    c.save_session_file(d.session_path.get());
  if (path_dialog("Load transfer function", d.tf_load, d.tf_path, "Load",
                  "A tauview TF JSON file or a ParaView colour-map preset."))
    c.load_tf_file(d.tf_path.get());
  if (path_dialog("Save transfer function", d.tf_save, d.tf_path, "Save", "Writes the TF as JSON."))
    c.save_tf_file(d.tf_path.get());
  if (path_dialog("Save render", d.render_save, d.render_path, "Save", "The rendered image, composited, as PNG."))
    c.save_render_png(d.render_path.get());
  if (path_dialog("Save window", d.window_save, d.window_path, "Save", "The whole window as PNG."))
    c.request_window_shot(d.window_path.get());

  if (d.error_pending) ImGui::OpenPopup("Error##modal"), d.error_pending = false;
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 32, 0), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal("Error##modal", nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", d.error_title.c_str());
    ImGui::PushTextWrapPos(0);
    ImGui::TextUnformatted(d.error_text.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("OK") || ImGui::IsKeyPressed(GLFW_KEY_ENTER, false) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false))
      ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  if (d.shortcuts) {
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Keyboard and mouse", &d.shortcuts,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
      static const char* rows[][2] = {
          {"Left drag (view)", "rotate (arcball)"},     {"Right / middle drag", "pan"},
          {"Wheel", "zoom"},                             {"R, double click (view)", "reset view"},
          {"O", "perspective / orthographic"},           {"Click (TF plot)", "add a point to the active curve"},
          {"Drag a point", "move it"},                   {"Right-click / Delete", "delete the point"},
          {"1 2 3 4", "active curve: opacity, red, green, blue"}, {"L", "log / linear histogram"},
          {"Ctrl+Z, Ctrl+Shift+Z", "undo, redo"},        {"Ctrl+O", "open a volume"},
          {"Ctrl+S", "save the transfer function"},      {"Ctrl+P", "save the render as PNG"},
          {"F12", "save the window as PNG (current folder)"}, {"Drop a file", "open it"},
          {"F1", "this list"},                           {"Ctrl+Q", "quit"}};
      if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit)) {
        for (auto& r : rows) {
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.35f, 1), "%s", r[0]);
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(r[1]);
        }
        ImGui::EndTable();
      }
    }
    ImGui::End();
  }
  if (d.about) {
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("About tauview", &d.about, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
      ImGui::Text("tauview: a multithreaded SIMD CPU volume raycaster");
      ImGui::TextDisabled("Pre-integrated transfer functions after Knittel.");
      ImGui::Text("Dear ImGui %s, GLFW %s", IMGUI_VERSION, glfwGetVersionString());
      ImGui::Text("OpenGL %s", reinterpret_cast<const char*>(gl::GetString(GL_VERSION)));
      ImGui::Text("Best ISA on this CPU: %s, %d hardware threads", isa_name(best_isa()), ThreadPool::hardware_threads());
    }
    ImGui::End();
  }
}

// [SECTION] Side panel

}  // namespace tauview::ui
