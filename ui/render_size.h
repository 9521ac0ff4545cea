// The size of the full-quality image for a view: the view's pixels times the Rendering panel's
// resolution (the render loop scales its interactive frames from it, render_loop.h).
#pragma once

#include <algorithm>
#include <cmath>

namespace tauview::ui {

struct RenderSize {
  int width = 0, height = 0;
};

// view_w, view_h: the view in framebuffer pixels; resolution in (0, 1].
inline RenderSize render_size(int view_w, int view_h, float resolution) {
  // At least 8 x 8: the renderer's tiles, and never an empty request.
  return {std::max(8, int(std::lround(view_w * resolution))), std::max(8, int(std::lround(view_h * resolution)))};
}

}  // namespace tauview::ui
