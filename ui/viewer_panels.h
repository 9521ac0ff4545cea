// The viewer's ImGui panels: thin widgets over ViewerController. They draw its state and forward
// what the user does to its methods; the only state they keep is presentation (which curve is
// active, a field being typed in, the UI scale). The window shell lays them out.
#pragma once

#include "imgui.h"
#include "status_line.h"
#include "tf_editor_widget.h"
#include "viewer_controller.h"

namespace tauview::ui {

struct PanelState {
  TfEditorView tf_view;
  // The data window field while it is typed in (applied when it is left or Enter is pressed).
  double window_field[2] = {0, 255};
  bool window_editing = false;
  float ui_scale = 1;
  // The UI's own figures for the status line: frames drawn per second and the UI thread's CPU
  // time per drawn frame (ImGui's frame, the display upload, the GL draw and swap; without a
  // GPU, llvmpipe rasterises on this thread).
  double ui_fps = 0, ui_ms = 0;
  int screenshot_counter = 0;  // F12's tauview_window_NNN.png
  StatusThrottle status;       // the status line's text during governed frames
};

// [SECTION] Menus, shortcuts and dialogs (viewer_menus.cpp)
void draw_menu_bar(ViewerController& c, PanelState& p);
void handle_shortcuts(ViewerController& c, PanelState& p);
void draw_dialogs(ViewerController& c);

// [SECTION] Side panel, view and status line (viewer_panels.cpp)
void draw_side_panel(ViewerController& c, PanelState& p, ImVec2 pos, ImVec2 size);
// The rendered image (`texture`, 0 for none) with the pointer forwarded to the camera;
// opaque_begin (may be null) runs in the GL draw before the image to switch blending off.
void draw_view(ViewerController& c, PanelState& p, ImVec2 pos, ImVec2 size, ImTextureID texture,
               ImDrawCallback opaque_begin);
void draw_status(ViewerController& c, PanelState& p, ImVec2 pos, ImVec2 size);

}  // namespace tauview::ui
