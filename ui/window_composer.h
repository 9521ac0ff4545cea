// Draws ImGui's frame into the window with everything but the view cached in a texture
// (compose_plan.h says what is redrawn and why that is exact). Per UI frame the window gets the
// cache's pixels outside the view (three or four blits) and the view's list; the cache is
// redrawn only inside the boxes of lists that changed. When the plan does not apply (a popup
// over the view, a framebuffer scale other than 1) the frame is drawn whole, as ImGui does.
// Needs a current GL 3.3 context, gl::load() and ImGui's OpenGL 3 backend initialised.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "compose_plan.h"
#include "gl_loader.h"

namespace tauview::ui {

class WindowComposer {
 public:
  WindowComposer() = default;
  ~WindowComposer();
  WindowComposer(const WindowComposer&) = delete;
  WindowComposer& operator=(const WindowComposer&) = delete;

  struct Result {
    bool composed = false;  // the cached path was taken (else the frame was drawn whole)
    long cache_px = 0;      // pixels of the cache redrawn this frame
    bool view_drawn = false;  // the view's list was drawn
  };
  // Draws `dd` (ImGui::GetDrawData() after ImGui::Render()) into the bound draw framebuffer
  // of fb_w x fb_h pixels over `background`. `view_owner` names the view's window; with
  // `view_opaque` its list begins with opaque pixels over all of its box (the rendered image,
  // drawn without blending), so the box needs no clear (a wrong promise fails the self-check).
  // `view_changed`: the view's texture got new pixels since the last call (with the window as
  // the cache, an unchanged view over an untouched box is not drawn again).
  Result draw(ImDrawData& dd, const char* view_owner, bool view_opaque, std::array<float, 3> background, int fb_w,
              int fb_h, bool view_changed = true);
  // Off: every frame is drawn whole (the cache is dropped).
  void set_enabled(bool on);
  // On: the window's own back buffer is the cache (no texture, no blits around the view; the
  // changed lists are redrawn in the window itself). Only where a swap keeps the back buffer's
  // pixels: Mesa's software drivers under X (llvmpipe, softpipe) copy it to the window and keep
  // it (measured under Xvfb), which GL does not promise in general (no GLX_EXT_buffer_age).
  void set_window_keeps_pixels(bool on);

  // Self-check (TAUVIEW_UI_CHECK=1, used by the e2e test): each composed frame is read back
  // and compared with the same frame drawn whole (then shown); a difference is reported on
  // stderr at once ("ui check: frame N: M pixels differ ..."), and after the first and every
  // 64 checked frames a line "ui check: N composed frames, all equal to a whole redraw".
  void set_check(bool on) { self_check_ = on; }
  long checked_frames() const { return checked_; }
  long differing_frames() const { return differing_; }

 private:
  struct Target {  // an RGBA8 texture and its framebuffer
    GLuint tex = 0, fbo = 0;
    int w = 0, h = 0;
  };
  // (Re)allocates `t` at w x h; true when it was (its contents are then undefined).
  static bool ensure(Target& t, int w, int h);
  static void release(Target& t);
  void draw_whole(ImDrawData& dd, std::array<float, 3> background, int fb_w, int fb_h);
  void check_against(ImDrawData& dd, std::array<float, 3> background, const PxRect& view, GLuint out_fbo, int fb_w,
                     int fb_h);
  Result draw_in_window(ImDrawData& dd, const ComposePlan& plan, bool view_opaque, bool view_changed,
                        std::array<float, 3> bg, GLuint out_fbo, int fb_w, int fb_h);

  DrawDataTracker tracker_;
  Target cache_, check_;
  std::array<float, 3> cache_background_{-1, -1, -1};
  bool enabled_ = true, self_check_ = false, keep_window_ = false;
  long checked_ = 0, differing_ = 0;
};

}  // namespace tauview::ui
