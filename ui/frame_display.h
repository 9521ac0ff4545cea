// The GL side of showing a rendered Frame: uploads the RGBA frame (float, or the 8-bit copy the
// render loop makes) to a texture and draws it
// with the project's shaders (shaders/display.*) into an RGBA8 target texture, composited over
// the background. The viewer shows the target with ImGui::Image; tests read it back.
// The viewer's path is show_view(): the 8-bit frame composited and magnified to the view's size
// on the CPU (compose_view) and uploaded as the target, which ImGui then draws one texel per
// pixel. Under llvmpipe (no GPU) that costs the UI thread less CPU than the GPU composite and a
// bilinear quad over the whole view did (docs/viewer.md, "The UI cost").
// Needs a current GL 3.3 core context and gl::load() done (compose_view needs neither).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gl_loader.h"
#include "frame_pool.h"
#include "render.h"

namespace tauview::ui {

class FrameDisplay {
 public:
  FrameDisplay() = default;
  ~FrameDisplay();
  FrameDisplay(const FrameDisplay&) = delete;
  FrameDisplay& operator=(const FrameDisplay&) = delete;

  // Compiles the shaders. Returns "" or the compile/link log.
  std::string init();
  // Uploads and composites. Restores the caller's framebuffer, viewport and program.
  void show(const Frame& frame, std::array<float, 3> background);
  // The same from the 8-bit copy (GL_UNSIGNED_BYTE: a quarter of the float upload; the viewer's
  // path). Its 8-bit storage adds at most half a step per channel before the composite.
  void show(const Frame8& frame, std::array<float, 3> background);
  // The frame composited over the background and magnified (or reduced) to out_w x out_h on
  // the CPU (compose_view), uploaded as the target texture; no GPU pass. Sampled nearest.
  void show_view(const Frame8& frame, std::array<float, 3> background, int out_w, int out_h);
  // The composited image (GL_RGBA8, width() x height(), row 0 = frame row 0).
  GLuint texture() const { return target_; }
  // How texture() is sampled when drawn: bilinear (a reduced frame magnified) or nearest.
  void set_smooth(bool smooth);
  int width() const { return width_; }
  int height() const { return height_; }
  // Reads the composited image back as RGBA8, row 0 = frame row 0.
  std::vector<uint8_t> read_back() const;

 private:
  void resize(int w, int h, bool bytes);
  void resize_target(int w, int h);
  void draw(int w, int h, GLenum type, const void* pixels, std::array<float, 3> background);

  GLuint program_ = 0, vao_ = 0, source_ = 0, target_ = 0, fbo_ = 0;
  GLint loc_frame_ = -1, loc_background_ = -1;
  int width_ = 0, height_ = 0;           // the target's
  int source_w_ = 0, source_h_ = 0;      // the source texture's
  bool smooth_ = true;
  bool source_bytes_ = false;  // the source texture is GL_RGBA8 (else GL_RGBA32F)
  Frame8 view_;                // show_view's image
  std::vector<uint8_t> rows_;  // compose_view's scratch
};

// The premultiplied 8-bit frame composited over `background` (c + (1 - a) bg, the background in
// 1/256 steps) and resampled to out_w x out_h with the bilinear filter of GL_LINEAR without
// mipmaps (texel centres at (i + 0.5) in / out - 0.5, clamped to the edge; 8-bit weights, each
// pass rounded to 8 bits: within 1/255 of exact per pass).
// Composite then filter equals filter then composite (both are linear in colour and opacity),
// which is what the GPU path computed. Opaque RGBA8 out; `scratch` is reused between calls.
void compose_view(const Frame8& frame, std::array<float, 3> background, int out_w, int out_h, Frame8& out,
                  std::vector<uint8_t>& scratch);

}  // namespace tauview::ui
