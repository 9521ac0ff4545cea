// The GL side of showing a rendered Frame: uploads the RGBA frame (float, or the 8-bit copy the
// render loop makes) to a texture and draws it
// with the project's shaders (shaders/display.*) into an RGBA8 target texture, composited over
// the background. The viewer shows the target with ImGui::Image; tests read it back.
// Needs a current GL 3.3 core context and gl::load() done.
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
  void draw(int w, int h, GLenum type, const void* pixels, std::array<float, 3> background);

  GLuint program_ = 0, vao_ = 0, source_ = 0, target_ = 0, fbo_ = 0;
  GLint loc_frame_ = -1, loc_background_ = -1;
  int width_ = 0, height_ = 0;
  bool smooth_ = true;
  bool source_bytes_ = false;  // the source texture is GL_RGBA8 (else GL_RGBA32F)
};

}  // namespace tauview::ui
