// The viewer's side panel (Volume, Transfer function, Rendering, Camera), the view area and the
// status line: widgets over ViewerController.
// [SECTION] Side panel sections
// [SECTION] View area (image, mouse)
// [SECTION] Status line
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "render_settings.h"
#include "status_line.h"
#include "tf_presets.h"
#include "thread_pool.h"
#include "viewer_panels.h"

namespace tauview::ui {

namespace {

const char* method_label(Method m) {
  switch (m) {
    case Method::standard: return "standard (post-class.)";
    case Method::preint: return "preint (paper)";
    case Method::preint_simple: return "preint-simple";
    case Method::preint_exact: return "preint-exact";
    case Method::preint_full: return "preint-full (2D table)";
    case Method::reference: return "reference (slow)";
  }
  return "?";
}

// [SECTION] Side panel sections

void draw_volume_section(ViewerController& c) {
  if (!ImGui::CollapsingHeader("Volume", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (c.loading()) {
    ImGui::TextDisabled("Loading %s", c.loading_spec().c_str());
    ImGui::ProgressBar(float(c.load_progress()), ImVec2(-1, 0));
  }
  if (!c.last_load_error().empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", c.last_load_error().c_str());
    ImGui::PopTextWrapPos();
  }
  if (!c.volume()) return;
  const Volume& v = c.volume()->volume->volume();
  ImGui::Text("%s", v.name.empty() ? c.volume()->spec.c_str() : v.name.c_str());
  ImGui::TextDisabled("%d x %d x %d  %s  spacing %.3g %.3g %.3g", v.dims[0], v.dims[1], v.dims[2],
                      sample_type_name(v.source_type), v.spacing.x, v.spacing.y, v.spacing.z);
  ImGui::TextDisabled("TF range %.4g .. %.4g   %s", c.volume()->window.lo, c.volume()->window.hi,
                      human_count(double(v.voxel_count())).c_str());
  if (ImGui::Button("Open...")) c.dialogs().open_volume = true;
  ImGui::SameLine();
  ImGui::TextDisabled("or drop a file on the window");
}

void draw_tf_section(ViewerController& c, PanelState& p) {
  if (!ImGui::CollapsingHeader("Transfer function", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (!c.volume()) return;
  // Active curve selector, coloured like the curves.
  static const ImVec4 colors[] = {{0.92f, 0.92f, 0.92f, 1}, {0.94f, 0.31f, 0.31f, 1}, {0.35f, 0.82f, 0.35f, 1},
                                  {0.35f, 0.55f, 1, 1}};
  static const char* labels[] = {"Opacity", "Red", "Green", "Blue"};
  for (int k = 0; k < kChannelCount; ++k) {
    if (k) ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Text, colors[k]);
    if (ImGui::RadioButton(labels[k], p.tf_view.active == Channel(k))) p.tf_view.active = Channel(k);
    ImGui::PopStyleColor();
  }
  const float w = ImGui::GetContentRegionAvail().x;
  tf_curve_editor("##tfplot", c.tf(), c.histogram(), p.tf_view, ImVec2(w, std::round(w * 0.55f)));
  tf_color_bar("##tfbar", c.tf(), ImVec2(w, 14 * p.ui_scale));
  tf_point_fields(c.tf());

  // Data window: the data values the table spans (the TF stays in data values). Applied when
  // the field is left or Enter is pressed, so typing does not rebuild on every key.
  if (!p.window_editing) p.window_field[0] = c.tf().window().lo, p.window_field[1] = c.tf().window().hi;
  ImGui::SetNextItemWidth(-ImGui::GetFontSize() * 8.5f);
  ImGui::InputScalarN("Data window", ImGuiDataType_Double, p.window_field, 2, nullptr, nullptr, "%.6g");
  p.window_editing = ImGui::IsItemActive();
  if (ImGui::IsItemDeactivatedAfterEdit() && !c.tf().set_window({p.window_field[0], p.window_field[1]}))
    p.window_field[0] = c.tf().window().lo, p.window_field[1] = c.tf().window().hi;
  ImGui::SameLine();
  ImGui::BeginDisabled(c.tf().window().lo == c.volume()->window.lo && c.tf().window().hi == c.volume()->window.hi);
  if (ImGui::SmallButton("Full")) c.tf().set_window(c.volume()->window);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Back to the volume's range, %.6g .. %.6g", c.volume()->window.lo, c.volume()->window.hi);

  // Threshold (drawn on the plot): segments whose s_max is below it are skipped.
  bool on = c.tf().threshold().has_value();
  if (ImGui::Checkbox("Threshold", &on)) set_threshold_enabled(c.tf(), on);
  ImGui::SameLine();
  ImGui::BeginDisabled(!on);
  double t = c.tf().threshold().value_or(c.tf().window().lo);
  const double lo = c.tf().window().lo, hi = c.tf().window().hi;
  ImGui::SetNextItemWidth(-1);
  bool moved = ImGui::SliderScalar("##threshold", ImGuiDataType_Double, &t, &lo, &hi, "%.4g");
  if (ImGui::IsItemActivated()) c.tf().checkpoint();
  if (moved && on) c.tf().set_threshold(t, false);
  ImGui::EndDisabled();

  int count = 0;
  const char* const* names = tf_preset_names(count);
  ImGui::SetNextItemWidth(-ImGui::GetFontSize() * 8.5f);
  if (int preset = c.preset(); ImGui::Combo("Preset", &preset, names, count)) c.apply_preset(preset);
  ImGui::BeginDisabled(!c.tf().can_undo());
  if (ImGui::Button("Undo")) c.tf().undo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!c.tf().can_redo());
  if (ImGui::Button("Redo")) c.tf().redo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Load")) c.dialogs().tf_load = true;
  ImGui::SameLine();
  if (ImGui::Button("Save")) c.dialogs().tf_save = true;
  ImGui::Checkbox("Log histogram", &p.tf_view.log_histogram);
  ImGui::SameLine();
  ImGui::TextDisabled("tables %.0f us, ESS %.0f us", c.scene().bake_us, c.scene().ess_us);
}

// Gradient lighting (renderer/lighting.h). The coefficients and the light only change the
// render options (live); the Shade checkbox also rebuilds the scene, whose tables depend on it.
void draw_lighting(ViewerController& c) {
  ImGui::Separator();
  ImGui::TextUnformatted("Lighting");
  Shading& sh = c.settings().shading;
  bool on = sh.on;
  if (ImGui::Checkbox("Shade", &on)) c.settings().shading.on = on, c.camera_changed();
  ImGui::BeginDisabled(!sh.on);
  const auto slider = [&c](const char* label, double& v, float lo, float hi, ImGuiSliderFlags flags) {
    float f = float(v);
    if (ImGui::SliderFloat(label, &f, lo, hi, "%.2f", flags | ImGuiSliderFlags_AlwaysClamp)) v = f, c.camera_changed();
  };
  slider("Ambient", sh.ambient, 0, 2, 0);
  slider("Diffuse", sh.diffuse, 0, 2, 0);
  slider("Specular", sh.specular, 0, 2, 0);
  slider("Specular power", sh.specular_power, 1, 128, ImGuiSliderFlags_Logarithmic);
  int light = sh.headlight ? 0 : 1;
  bool light_changed = ImGui::RadioButton("Headlight", &light, 0);
  ImGui::SameLine();
  light_changed |= ImGui::RadioButton("Fixed light", &light, 1);
  if (light_changed) sh.headlight = light == 0, c.camera_changed();
  ImGui::BeginDisabled(sh.headlight);
  slider("Light azimuth", sh.light_azimuth, -180, 180, 0);
  slider("Light elevation", sh.light_elevation, -90, 90, 0);
  ImGui::EndDisabled();
  // Slicer's gradient opacity: extinction scaled by the gradient magnitude's ramp from lo to hi
  // (data units per world unit), live like the coefficients.
  if (ImGui::Checkbox("Gradient opacity", &sh.gradient_opacity)) c.camera_changed();
  ImGui::BeginDisabled(!sh.gradient_opacity);
  float range[2] = {float(sh.gradient_lo), float(sh.gradient_hi)};
  const float top = c.volume() ? float(c.tf().window().hi - c.tf().window().lo) : 255.0f;
  if (ImGui::DragFloatRange2("##gradient_range", &range[0], &range[1], std::max(top / 500, 0.001f), 0, top, "lo %.3g",
                             "hi %.3g", ImGuiSliderFlags_AlwaysClamp)) {
    // validate() wants 0 <= lo < hi.
    sh.gradient_lo = std::max(0.0f, range[0]);
    sh.gradient_hi = std::max(double(range[1]), sh.gradient_lo + 1e-6);
    c.camera_changed();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Gradient magnitude (data units per world unit) from transparent to full opacity");
  ImGui::EndDisabled();
  ImGui::EndDisabled();
}

void draw_render_section(ViewerController& c) {
  if (!ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushItemWidth(-ImGui::GetFontSize() * 8.5f);
  if (ImGui::BeginCombo("Method", method_label(c.settings().scene.method))) {
    for (Method m : kAllMethods)
      if (ImGui::Selectable(method_label(m), m == c.settings().scene.method)) c.settings().scene.method = m;
    ImGui::EndCombo();
  }
  float step = float(c.settings().scene.step);
  if (ImGui::SliderFloat("Sample distance", &step, 0.05f, 4.0f, "%.3f", ImGuiSliderFlags_Logarithmic))
    set_sample_distance(c.settings().scene, step);
  // Larger summed tables resolve 16-bit data more finely (preint-full's 2D table stays 256).
  const int sizes[] = {256, 1024, 4096};
  if (ImGui::BeginCombo("Table size", std::to_string(c.settings().scene.table_size).c_str())) {
    for (int n : sizes)
      if (ImGui::Selectable(std::to_string(n).c_str(), n == c.settings().scene.table_size)) c.settings().scene.table_size = n;
    ImGui::EndCombo();
  }
  bool ert = early_termination(c.settings().engine);
  if (ImGui::Checkbox("Early ray termination", &ert)) set_early_termination(c.settings().engine, ert), c.camera_changed();
  if (ImGui::Checkbox("Empty-space skipping", &c.settings().engine.ess)) c.camera_changed();
  const int hw = ThreadPool::hardware_threads();
  int threads = threads_shown(c.settings().engine, hw);
  if (ImGui::SliderInt("Threads", &threads, 1, std::max(hw, 1))) c.settings().engine.threads = threads, c.camera_changed();
  if (ImGui::BeginCombo("ISA", isa_name(c.settings().engine.isa))) {
    for (Isa i : {Isa::automatic, Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
      const bool ok = i == Isa::automatic || isa_available(i);
      std::string label = isa_name(i);
      if (i == Isa::automatic) label += std::string(" (") + isa_name(best_isa()) + ")";
      if (!ok) label += " (not available)";
      if (ImGui::Selectable(label.c_str(), i == c.settings().engine.isa, ok ? 0 : ImGuiSelectableFlags_Disabled))
        c.settings().engine.isa = i, c.camera_changed();
    }
    ImGui::EndCombo();
  }
  // The voxel layout: auto shows what it chose (the redundant layout is built on its first frame).
  const auto layout_label = [&](LayoutMode m) {
    std::string label = layout_mode_label(m);
    if (m == LayoutMode::automatic) label += std::string(" (") + layout_name(c.layout()) + ")";
    return label;
  };
  if (ImGui::BeginCombo("Voxel layout", layout_label(c.layout_mode()).c_str())) {
    for (int i = 0; i < kLayoutModeCount; ++i)
      if (ImGui::Selectable(layout_label(LayoutMode(i)).c_str(), LayoutMode(i) == c.layout_mode()))
        c.set_layout_mode(LayoutMode(i));
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered() && c.volume())
    ImGui::SetTooltip("redundant: 8 corners per cell, %s bytes more; auto takes it under a quarter of RAM",
                      human_count(double(c.volume()->volume->redundant_bytes())).c_str());
  int pct = resolution_percent(c.resolution());
  if (ImGui::SliderInt("Resolution", &pct, 25, 100, "%d%%"))
    c.resolution() = resolution_from_percent(pct), c.camera_changed();
  if (ImGui::ColorEdit3("Background", c.background().data(), ImGuiColorEditFlags_NoInputs)) c.background_changed();
  draw_lighting(c);
  ImGui::PopItemWidth();
}

void draw_camera_section(ViewerController& c) {
  if (!ImGui::CollapsingHeader("Camera")) return;
  int proj = c.arcball().ortho ? 1 : 0;
  bool proj_changed = ImGui::RadioButton("Perspective", &proj, 0);
  ImGui::SameLine();
  proj_changed |= ImGui::RadioButton("Orthographic", &proj, 1);
  if (proj_changed) c.arcball().ortho = proj == 1, c.camera_changed();
  ImGui::PushItemWidth(-ImGui::GetFontSize() * 8.5f);
  float fov = float(c.arcball().fov_deg), zoom = float(c.arcball().zoom);
  ImGui::BeginDisabled(c.arcball().ortho);
  if (ImGui::SliderFloat("Field of view", &fov, 5, 90, "%.0f deg")) c.arcball().fov_deg = fov, c.camera_changed();
  ImGui::EndDisabled();
  if (ImGui::SliderFloat("Zoom", &zoom, 0.05f, 50, "%.2f", ImGuiSliderFlags_Logarithmic))
    c.arcball().zoom = zoom, c.camera_changed();
  ImGui::PopItemWidth();
  if (ImGui::Button("Reset view")) c.reset_view();
}

}  // namespace

void draw_side_panel(ViewerController& c, PanelState& p, ImVec2 pos, ImVec2 size) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::Begin("##panel", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_AlwaysVerticalScrollbar);
  // Rows never need horizontal scrolling; keep a stray scroll (focus, wide text) from hiding the left edge.
  if (ImGui::GetScrollX() != 0) ImGui::SetScrollX(0);
  draw_volume_section(c);
  draw_tf_section(c, p);
  draw_render_section(c);
  draw_camera_section(c);
  ImGui::End();
}

// [SECTION] View area (image, mouse)

void draw_view(ViewerController& c, PanelState& p, ImVec2 pos, ImVec2 size, ImTextureID texture,
               ImDrawCallback opaque_begin) {
  ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  // No window background: the shell clears to the background colour, and under llvmpipe every
  // blended full-view fill costs milliseconds of the cores the renderer uses.
  ImGui::Begin("##view", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse |
                   ImGuiWindowFlags_NoBackground);
  ImGui::PopStyleVar();
  c.set_view_size(int(size.x * io.DisplayFramebufferScale.x), int(size.y * io.DisplayFramebufferScale.y));
  ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##canvas", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (texture && c.shown().frame) {
    // The composited image is opaque: drawn without blending (opaque_begin), then ImGui's state back.
    if (opaque_begin) dl->AddCallback(opaque_begin, nullptr);
    dl->AddImage(texture, p0, ImVec2(p0.x + size.x, p0.y + size.y));
    if (opaque_begin) dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  }

  // Mouse: arcball on the left button, pan on right/middle, wheel zoom. Normalised by the
  // shorter side (arcball) or the height (pan, in view heights).
  const bool active = ImGui::IsItemActive();
  const float shorter = std::max(1.0f, std::min(size.x, size.y));
  if (active && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    auto nx = [&](float x) { return (2.0 * (x - p0.x) - size.x) / shorter; };
    auto ny = [&](float y) { return (size.y - 2.0 * (y - p0.y)) / shorter; };
    ImVec2 cur = io.MousePos, prev(cur.x - io.MouseDelta.x, cur.y - io.MouseDelta.y);
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) c.rotate(nx(prev.x), ny(prev.y), nx(cur.x), ny(cur.y));
    else c.pan(2.0 * io.MouseDelta.x / size.y, -2.0 * io.MouseDelta.y / size.y);
  }
  if (!active) c.end_drag();
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) c.zoom(io.MouseWheel);
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) c.reset_view();

  // Overlays: what is happening, in the corner, unobtrusive.
  const float pad = 8 * p.ui_scale;
  if (c.loading()) {
    ImVec2 mid(p0.x + size.x * 0.5f, p0.y + size.y * 0.5f);
    ImGui::SetCursorScreenPos(ImVec2(mid.x - 150 * p.ui_scale, mid.y));
    ImGui::PushItemWidth(300 * p.ui_scale);
    ImGui::ProgressBar(float(c.load_progress()), ImVec2(300 * p.ui_scale, 0), ("Loading " + c.loading_spec()).c_str());
    ImGui::PopItemWidth();
  }
  // What the image on screen is: a governed frame while interacting, a refinement pass (the
  // share of pixels cast so far), or the final image.
  if (const DisplayFrame& f = c.shown(); f.frame) {
    char text[64];
    if (f.pass == Pass::interactive) std::snprintf(text, sizeof text, "interactive %.0f%%", 100 * f.scale);
    else if (f.pass == Pass::refine) std::snprintf(text, sizeof text, "refining %.0f%%", 100 * f.exact_fraction);
    else std::snprintf(text, sizeof text, c.render_busy() ? "rendering" : "final");
    dl->AddText(ImVec2(p0.x + pad, p0.y + pad), IM_COL32(255, 255, 255, f.pass == Pass::final ? 90 : 160), text);
  }
  if (!c.shown().error.empty())
    dl->AddText(ImVec2(p0.x + pad, p0.y + size.y - pad - ImGui::GetFontSize()), IM_COL32(255, 110, 100, 255),
                ("render error: " + c.shown().error).c_str());
  if (!c.scene_error().empty())
    dl->AddText(ImVec2(p0.x + pad, p0.y + size.y - 2 * (pad + ImGui::GetFontSize())), IM_COL32(255, 110, 100, 255),
                c.scene_error().c_str());
  ImGui::End();
}

// [SECTION] Status line

void draw_status(ViewerController& c, PanelState& p, ImVec2 pos, ImVec2 size) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8 * p.ui_scale, 3 * p.ui_scale));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImGui::GetStyle().Colors[ImGuiCol_MenuBarBg]);
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PopStyleColor();
  ImGui::PopStyleVar();
  if (c.shown().frame) {
    const RenderStats& st = c.shown().stats;
    StatusFigures f;
    f.ms = c.shown().render_ms, f.ui_fps = p.ui_fps, f.ui_ms = p.ui_ms, f.samples = st.samples;
    f.layout = c.layout();
    f.width = c.shown().frame->width, f.height = c.shown().frame->height;
    f.method = c.built_params().method, f.isa = st.isa;
    f.table_size = c.built_params().table_size, f.bake_us = c.scene().bake_us, f.ess_us = c.scene().ess_us;
    const bool interactive = c.shown().pass == Pass::interactive;
    ImGui::TextUnformatted(p.status.update(format_status_line(f), interactive, ImGui::GetTime()).c_str());
  } else {
    ImGui::TextDisabled("no frame yet");
  }
  if (const std::string msg = c.status_message(); !msg.empty()) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.6f, 0.9f, 0.6f, 1), "  %s", msg.c_str());
  }
  ImGui::End();
}

}  // namespace tauview::ui
