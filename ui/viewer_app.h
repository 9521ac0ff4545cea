// The interactive viewer: a GLFW window with Dear ImGui panels around the CPU raycaster's image.
// See docs/viewer.md for what the user can do; the state behind it is ViewerController.
#pragma once

#include "viewer_controller.h"

namespace tauview::ui {

// Runs until the window closes; returns the exit code. Throws Error when no window can be
// opened (no DISPLAY, no OpenGL 3.3).
int run_viewer(const ViewerConfig& config);

}  // namespace tauview::ui
