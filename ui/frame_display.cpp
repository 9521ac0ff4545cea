#include "frame_display.h"

#include "shaders_embedded.h"

namespace tauview::ui {

namespace {

GLuint compile(GLenum type, const char* src, std::string& log) {
  GLuint s = gl::CreateShader(type);
  gl::ShaderSource(s, 1, &src, nullptr);
  gl::CompileShader(s);
  GLint ok = 0;
  gl::GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char buf[2048] = {};
    gl::GetShaderInfoLog(s, sizeof buf, nullptr, buf);
    log += std::string(type == GL_VERTEX_SHADER ? "display.vert: " : "display.frag: ") + buf;
    gl::DeleteShader(s);
    return 0;
  }
  return s;
}

}  // namespace

FrameDisplay::~FrameDisplay() {
  // Only when GL was loaded (a display that never saw a context owns nothing).
  if (!gl::DeleteTextures) return;
  if (fbo_) gl::DeleteFramebuffers(1, &fbo_);
  if (source_) gl::DeleteTextures(1, &source_);
  if (target_) gl::DeleteTextures(1, &target_);
  if (vao_) gl::DeleteVertexArrays(1, &vao_);
  if (program_) gl::DeleteProgram(program_);
}

std::string FrameDisplay::init() {
  std::string log;
  GLuint vs = compile(GL_VERTEX_SHADER, shaders::kDisplayVert, log);
  GLuint fs = compile(GL_FRAGMENT_SHADER, shaders::kDisplayFrag, log);
  if (!vs || !fs) return log;
  program_ = gl::CreateProgram();
  gl::AttachShader(program_, vs);
  gl::AttachShader(program_, fs);
  gl::LinkProgram(program_);
  gl::DeleteShader(vs);
  gl::DeleteShader(fs);
  GLint ok = 0;
  gl::GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char buf[2048] = {};
    gl::GetProgramInfoLog(program_, sizeof buf, nullptr, buf);
    return std::string("display shaders: ") + buf;
  }
  loc_frame_ = gl::GetUniformLocation(program_, "frame");
  loc_background_ = gl::GetUniformLocation(program_, "background");
  gl::GenVertexArrays(1, &vao_);
  return "";
}

void FrameDisplay::resize(int w, int h, bool bytes) {
  if (w == width_ && h == height_ && source_ && bytes == source_bytes_) return;
  if (!source_) gl::GenTextures(1, &source_);
  if (!target_) gl::GenTextures(1, &target_);
  if (!fbo_) gl::GenFramebuffers(1, &fbo_);
  gl::BindTexture(GL_TEXTURE_2D, source_);
  if (bytes) gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  else gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
  source_bytes_ = bytes;
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl::BindTexture(GL_TEXTURE_2D, target_);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  // Linear: a reduced frame (while dragging) is magnified smoothly by ImGui::Image.
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  smooth_ = true;
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  GLint prev_fbo = 0;
  gl::GetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target_, 0);
  gl::BindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  width_ = w, height_ = h;
}

void FrameDisplay::set_smooth(bool smooth) {
  if (!target_ || smooth == smooth_) return;
  GLint prev_tex = 0;
  gl::GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  gl::BindTexture(GL_TEXTURE_2D, target_);
  const GLint f = smooth ? GL_LINEAR : GL_NEAREST;
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
  gl::BindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
  smooth_ = smooth;
}

void FrameDisplay::show(const Frame& frame, std::array<float, 3> bg) {
  draw(frame.width, frame.height, GL_FLOAT, frame.rgba.data(), bg);
}

void FrameDisplay::show(const Frame8& frame, std::array<float, 3> bg) {
  draw(frame.width, frame.height, GL_UNSIGNED_BYTE, frame.rgba.data(), bg);
}

void FrameDisplay::draw(int w, int h, GLenum type, const void* pixels, std::array<float, 3> bg) {
  if (w <= 0 || h <= 0 || !program_) return;
  resize(w, h, type == GL_UNSIGNED_BYTE);
  GLint prev_fbo = 0, prev_program = 0, prev_tex = 0, prev_vao = 0, vp[4] = {};
  gl::GetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
  gl::GetIntegerv(GL_CURRENT_PROGRAM, &prev_program);
  gl::GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  gl::GetIntegerv(GL_VERTEX_ARRAY_BINDING, &prev_vao);
  gl::GetIntegerv(GL_VIEWPORT, vp);

  gl::ActiveTexture(GL_TEXTURE0);
  gl::BindTexture(GL_TEXTURE_2D, source_);
  gl::PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl::PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  gl::TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, type, pixels);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::Viewport(0, 0, w, h);
  gl::Disable(GL_BLEND);
  gl::Disable(GL_SCISSOR_TEST);
  gl::Disable(GL_DEPTH_TEST);
  gl::UseProgram(program_);
  gl::Uniform1i(loc_frame_, 0);
  gl::Uniform3f(loc_background_, bg[0], bg[1], bg[2]);
  gl::BindVertexArray(vao_);
  gl::DrawArrays(GL_TRIANGLES, 0, 3);

  gl::BindVertexArray(GLuint(prev_vao));
  gl::UseProgram(GLuint(prev_program));
  gl::BindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
  gl::BindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  gl::Viewport(vp[0], vp[1], vp[2], vp[3]);
}

std::vector<uint8_t> FrameDisplay::read_back() const {
  std::vector<uint8_t> px(size_t(width_) * height_ * 4);
  if (px.empty()) return px;
  GLint prev_fbo = 0;
  gl::GetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  gl::BindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  return px;
}

}  // namespace tauview::ui
