#include "frame_display.h"

#include <algorithm>
#include <cmath>
#include <cstring>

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

// One output coordinate's two source texels and the weight of the second, in 1/256.
struct Tap {
  int i0, i1;
  uint16_t w;
};

std::vector<Tap> taps(int n_in, int n_out) {
  std::vector<Tap> t(static_cast<size_t>(n_out));
  for (int o = 0; o < n_out; ++o) {
    const double u = (o + 0.5) * n_in / n_out - 0.5;
    const double f = std::floor(u);
    const int i = int(f);
    t[size_t(o)] = {std::clamp(i, 0, n_in - 1), std::clamp(i + 1, 0, n_in - 1), uint16_t(std::lround((u - f) * 256))};
    if (t[size_t(o)].w == 256) t[size_t(o)] = {t[size_t(o)].i1, t[size_t(o)].i1, 0};
  }
  return t;
}

}  // namespace

void compose_view(const Frame8& frame, std::array<float, 3> bg, int out_w, int out_h, Frame8& out,
                  std::vector<uint8_t>& scratch) {
  const int w = frame.width, h = frame.height;
  out.reshape(out_w, out_h);
  if (w <= 0 || h <= 0 || out_w <= 0 || out_h <= 0) return;
  // The background's share of a pixel of opacity a is (255 - a) bg, here in 1/256 steps of
  // bg (at most half a step of error): 16-bit integer arithmetic the compiler vectorises.
  uint16_t bq[3];
  for (int c = 0; c < 3; ++c) bq[c] = uint16_t(std::lround(std::clamp(double(bg[size_t(c)]), 0.0, 1.0) * 256));
  auto composite = [&bq](const uint8_t* src, uint8_t* dst, size_t n) {
    // Whole pixels as little-endian uint32 (R in the low byte; x86, the project's only target).
    for (size_t i = 0; i < n; ++i) {
      uint32_t p;
      std::memcpy(&p, src + 4 * i, 4);
      const uint32_t inv = 255 - (p >> 24);
      const uint32_t r = std::min<uint32_t>(255, (p & 255) + ((inv * bq[0] + 128) >> 8));
      const uint32_t g = std::min<uint32_t>(255, ((p >> 8) & 255) + ((inv * bq[1] + 128) >> 8));
      const uint32_t b = std::min<uint32_t>(255, ((p >> 16) & 255) + ((inv * bq[2] + 128) >> 8));
      const uint32_t q = r | g << 8 | b << 16 | 0xff000000u;
      std::memcpy(dst + 4 * i, &q, 4);
    }
  };
  if (w == out_w && h == out_h) {  // one texel per pixel: the composite alone
    composite(frame.rgba.data(), out.rgba.data(), size_t(w) * h);
    return;
  }
  // Separable: every source row composited and filtered across to out_w (rounded to 8 bits),
  // then each output row is a blend of two of those rows.
  const std::vector<Tap> tx = taps(w, out_w), ty = taps(h, out_h);
  const size_t row = size_t(out_w) * 4;
  scratch.resize(row * size_t(h) + size_t(w) * 4);
  uint8_t* src_row = &scratch[row * size_t(h)];
  for (int y = 0; y < h; ++y) {
    composite(&frame.rgba[size_t(y) * w * 4], src_row, size_t(w));
    uint8_t* d = &scratch[row * size_t(y)];
    // Per channel (p0 (256 - w) + p1 w + 128) >> 8, two channels at a time in the 16-bit halves
    // of a uint32 (R and B, then G and A): each half holds at most 255 * 256 + 128, so nothing
    // carries into the other. The same bits as the per-channel loop (which did not vectorise):
    // compose_view of a 262x227 frame to 875x756 went from 1.20 to 0.88 ms (median of 201).
    for (int x = 0; x < out_w; ++x) {
      const Tap& t = tx[size_t(x)];
      uint32_t p0, p1;
      std::memcpy(&p0, &src_row[size_t(t.i0) * 4], 4);
      std::memcpy(&p1, &src_row[size_t(t.i1) * 4], 4);
      const uint32_t w1 = t.w, w0 = 256u - t.w;
      const uint32_t rb = ((p0 & 0xff00ffu) * w0 + (p1 & 0xff00ffu) * w1 + 0x800080u) >> 8 & 0xff00ffu;
      const uint32_t ga = (((p0 >> 8) & 0xff00ffu) * w0 + ((p1 >> 8) & 0xff00ffu) * w1 + 0x800080u) & 0xff00ff00u;
      const uint32_t q = rb | ga;
      std::memcpy(d + size_t(x) * 4, &q, 4);
    }
  }
  for (int y = 0; y < out_h; ++y) {
    const Tap& t = ty[size_t(y)];
    const uint8_t* __restrict r0 = &scratch[row * size_t(t.i0)];
    const uint8_t* __restrict r1 = &scratch[row * size_t(t.i1)];
    const uint16_t w1 = t.w, w0 = uint16_t(256 - t.w);
    uint8_t* __restrict d = &out.rgba[row * size_t(y)];
    for (size_t i = 0; i < row; ++i) d[i] = uint8_t((uint16_t(r0[i] * w0) + uint16_t(r1[i] * w1) + 128u) >> 8);
  }
}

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
  if (!(source_ && w == source_w_ && h == source_h_ && bytes == source_bytes_)) {
    if (!source_) gl::GenTextures(1, &source_);
    gl::BindTexture(GL_TEXTURE_2D, source_);
    if (bytes) gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    else gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
    source_bytes_ = bytes, source_w_ = w, source_h_ = h;
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  resize_target(w, h);
}

void FrameDisplay::resize_target(int w, int h) {
  if (w == width_ && h == height_ && target_) return;
  if (!target_) gl::GenTextures(1, &target_);
  if (!fbo_) gl::GenFramebuffers(1, &fbo_);
  GLint prev_tex = 0, prev_fbo = 0;
  gl::GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  gl::BindTexture(GL_TEXTURE_2D, target_);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  // Linear by default: a reduced frame (while dragging) is magnified smoothly by ImGui::Image.
  const GLint f = smooth_ ? GL_LINEAR : GL_NEAREST;
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl::BindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
  gl::GetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target_, 0);
  gl::BindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  width_ = w, height_ = h;
}

void FrameDisplay::show_view(const Frame8& frame, std::array<float, 3> bg, int out_w, int out_h) {
  if (frame.width <= 0 || frame.height <= 0 || out_w <= 0 || out_h <= 0) return;
  compose_view(frame, bg, out_w, out_h, view_, rows_);
  resize_target(out_w, out_h);
  GLint prev_tex = 0;
  gl::GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  gl::BindTexture(GL_TEXTURE_2D, target_);
  gl::PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl::PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  gl::TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, out_w, out_h, GL_RGBA, GL_UNSIGNED_BYTE, view_.rgba.data());
  gl::BindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
}

void FrameDisplay::set_smooth(bool smooth) {
  if (smooth == smooth_) return;
  smooth_ = smooth;
  if (!target_) return;
  GLint prev_tex = 0;
  gl::GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  gl::BindTexture(GL_TEXTURE_2D, target_);
  const GLint f = smooth ? GL_LINEAR : GL_NEAREST;
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
  gl::BindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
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
