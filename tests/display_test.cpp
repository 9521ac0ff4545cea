// The display path under OSMesa (no window): a rendered Frame is uploaded, drawn with the
// project's shaders into the display target, read back with glReadPixels and compared with the
// CPU's composite + 8-bit rounding. Tolerance: 1/255 per channel (GPU float-to-unorm rounding may
// differ from the CPU's by one step). GL entry points come from OSMesaGetProcAddress, so
// glvnd's libGL can never intercept them (PLATFORM.md).
#include <gtest/gtest.h>

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "frame_display.h"
#include "frame_pool.h"
#include "io/image_io.h"
#include "render.h"

using namespace tauview;

// Mesa keeps driver allocations until exit: under the ASan pass, LeakSanitizer would report
// them as this test's leaks. (Only read by ASan builds.)
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }

namespace {

class OsMesa : public ::testing::Test {
 protected:
  void SetUp() override {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    ASSERT_NE(ctx_, nullptr) << "OSMesa could not create a 3.3 core context";
    buffer_.assign(64 * 64 * 4, 0);
    ASSERT_TRUE(OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 64, 64));
    const char* missing = gl::load([](const char* n) { return reinterpret_cast<void*>(OSMesaGetProcAddress(n)); });
    ASSERT_EQ(missing, nullptr) << missing;
  }
  void TearDown() override {
    if (ctx_) OSMesaDestroyContext(ctx_);
  }
  OSMesaContext ctx_ = nullptr;
  std::vector<uint8_t> buffer_;
};

void save_failure(const std::string& name, const Image8& expected, const std::vector<uint8_t>& rgba, int w, int h) {
  std::filesystem::create_directories(TAUVIEW_TEST_OUTPUT_DIR);
  Image8 got{w, h, 3, {}};
  for (size_t i = 0; i < size_t(w) * h; ++i)
    for (int c = 0; c < 3; ++c) got.pixels.push_back(rgba[i * 4 + c]);
  write_png(std::string(TAUVIEW_TEST_OUTPUT_DIR) + "/" + name + "_rendered.png", got);
  write_png(std::string(TAUVIEW_TEST_OUTPUT_DIR) + "/" + name + "_reference.png", expected);
}

}  // namespace

TEST_F(OsMesa, ContextIsCoreAndShadersCompile) {
  const char* version = reinterpret_cast<const char*>(gl::GetString(GL_VERSION));
  ASSERT_NE(version, nullptr);
  ui::FrameDisplay d;
  EXPECT_EQ(d.init(), "");
}

TEST_F(OsMesa, RowZeroOfTheFrameIsRowZeroOfTheTarget) {
  ui::FrameDisplay d;
  ASSERT_EQ(d.init(), "");
  Frame f;
  f.resize(5, 3);  // odd sizes: no row padding assumptions
  float* p = &f.rgba[0];  // top-left: opaque red
  p[0] = 1, p[3] = 1;
  float* q = &f.rgba[(2 * 5 + 4) * 4];  // bottom-right: half-transparent premultiplied green
  q[1] = 0.5f, q[3] = 0.5f;
  d.show(f, {0, 0, 1});
  auto px = d.read_back();
  ASSERT_EQ(px.size(), size_t(5 * 3 * 4));
  EXPECT_EQ(px[0], 255);
  EXPECT_EQ(px[2], 0);
  const uint8_t* b = &px[(2 * 5 + 4) * 4];
  EXPECT_EQ(b[0], 0);
  EXPECT_NEAR(b[1], 128, 1);  // 0.5 + 0 * blue
  EXPECT_NEAR(b[2], 128, 1);  // (1 - 0.5) * blue
  const uint8_t* mid = &px[(1 * 5 + 2) * 4];  // empty pixel: the background
  EXPECT_EQ(mid[2], 255);
  EXPECT_EQ(mid[0], 0);
}

TEST_F(OsMesa, RenderedFrameMatchesTheCpuComposite) {
  ui::FrameDisplay d;
  ASSERT_EQ(d.init(), "");
  auto pv = std::make_shared<PreparedVolume>(make_builtin("nested-spheres"));
  TransferFunction tf = default_tf(pv->volume());
  Scene scene = make_scene(pv, tf, Method::preint, 0.5, std::nullopt);
  OrbitParams orbit;
  orbit.azimuth_deg = 30, orbit.elevation_deg = 20, orbit.pan_y = 0.15;  // not symmetric in y
  RenderOptions o;
  o.width = 96, o.height = 64;
  Frame f;
  render_frame(scene, orbit_camera(orbit, pv->volume().bounding_radius()), o, f);
  const std::array<float, 3> bg{0.1f, 0.15f, 0.2f};
  // Twice, the second at another size: the target is resized and re-drawn.
  Frame small;
  small.resize(7, 9);
  d.show(small, bg);
  d.show(f, bg);
  ASSERT_EQ(d.width(), 96);
  auto px = d.read_back();
  Image8 expected = to_8bit(composite(f, bg));
  int worst = 0;
  for (size_t i = 0; i < size_t(96 * 64); ++i)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(px[i * 4 + c]) - int(expected.pixels[i * 3 + c])));
  if (worst > 1) save_failure("display_rendered_frame", expected, px, 96, 64);
  EXPECT_LE(worst, 1) << "max channel difference in 1/255 steps";
  // The image is not trivially uniform (so the comparison means something).
  int lit = 0;
  for (size_t i = 0; i < size_t(96 * 64); ++i) lit += expected.pixels[i * 3] > 60;
  EXPECT_GT(lit, 100);
}

TEST_F(OsMesa, EightBitCopyMatchesTheCpuCompositeWithinTwoSteps) {
  // The viewer's path: the render loop's 8-bit copy (to_rgba8) uploaded as GL_UNSIGNED_BYTE.
  // Tolerance 2/255: the copy's rounding (half a step of colour, and of opacity times the
  // background) comes before the composite's own rounding.
  ui::FrameDisplay d;
  ASSERT_EQ(d.init(), "");
  auto pv = std::make_shared<PreparedVolume>(make_builtin("nested-spheres"));
  Scene scene = make_scene(pv, default_tf(pv->volume()), Method::preint, 0.5, std::nullopt);
  OrbitParams orbit;
  orbit.azimuth_deg = 50, orbit.elevation_deg = -10, orbit.pan_y = 0.15;
  RenderOptions o;
  o.width = 80, o.height = 56;
  Frame f;
  render_frame(scene, orbit_camera(orbit, pv->volume().bounding_radius()), o, f);
  const std::array<float, 3> bg{0.6f, 0.3f, 0.1f};
  d.show(f, bg);  // the float path first: the source texture changes format in between
  ui::Frame8 f8;
  ui::to_rgba8(f, f8);
  d.show(f8, bg);
  ASSERT_EQ(d.width(), 80);
  const auto px = d.read_back();
  const Image8 expected = to_8bit(composite(f, bg));
  int worst = 0;
  for (size_t i = 0; i < size_t(80 * 56); ++i)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(px[i * 4 + c]) - int(expected.pixels[i * 3 + c])));
  if (worst > 2) save_failure("display_eight_bit", expected, px, 80, 56);
  EXPECT_LE(worst, 2) << "max channel difference in 1/255 steps";
  int lit = 0, mixed = 0;  // not trivially uniform, and translucent pixels blend the background
  for (size_t i = 0; i < size_t(80 * 56); ++i) {
    lit += expected.pixels[i * 3] > 160;
    mixed += f.rgba[i * 4 + 3] > 0.1f && f.rgba[i * 4 + 3] < 0.9f;
  }
  EXPECT_GT(lit, 100);
  EXPECT_GT(mixed, 20);
}

TEST(Frame8, ToRgba8RoundsAndClamps) {
  Frame f;
  f.resize(2, 1);
  const float v[8] = {0.0f, 1.0f, 0.5f, 1.0f / 255 * 0.49f, -0.25f, 1.75f, std::nanf(""), 254.5f / 255};
  std::copy(v, v + 8, f.rgba.begin());
  ui::Frame8 out;
  ui::to_rgba8(f, out);
  ASSERT_EQ(out.width, 2);
  ASSERT_EQ(out.height, 1);
  const uint8_t want[8] = {0, 255, 128, 0, 0, 255, 0, 255};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(out.rgba[size_t(i)], want[i]) << i << ": " << v[i];
}

// The viewer's path (show_view): composited and magnified on the CPU (compose_view).
TEST(ComposeView, BilinearAsGlLinearWithEdgeClampKnownValues) {
  // Two texels across (opaque red 200, transparent) over blue, magnified to four pixels. GL's
  // sample points are u = (x + 0.5) * 2 / 4 - 0.5 = -0.25, 0.25, 0.75, 1.25 texels: clamped,
  // 1/4 and 3/4 of the way, clamped. The transparent texel composites to the background (255).
  ui::Frame8 f;
  f.reshape(2, 1);
  const uint8_t px[8] = {200, 0, 0, 255, 0, 0, 0, 0};
  std::copy(px, px + 8, f.rgba.begin());
  ui::Frame8 out;
  std::vector<uint8_t> scratch;
  ui::compose_view(f, {0, 0, 1}, 4, 1, out, scratch);
  ASSERT_EQ(out.width, 4);
  ASSERT_EQ(out.height, 1);
  // (200 * 192 + 128) >> 8 = 150, (255 * 64 + 128) >> 8 = 64, and the mirror.
  const uint8_t want[4][4] = {{200, 0, 0, 255}, {150, 0, 64, 255}, {50, 0, 191, 255}, {0, 0, 255, 255}};
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(out.rgba[size_t(x * 4 + c)], want[x][c]) << "x " << x << " channel " << c;
  // Vertically the same filter: one row to three, the middle row exactly the source.
  f.reshape(1, 2);
  const uint8_t col[8] = {0, 100, 0, 255, 0, 0, 0, 255};
  std::copy(col, col + 8, f.rgba.begin());
  ui::compose_view(f, {0, 0, 0}, 1, 4, out, scratch);
  EXPECT_EQ(out.rgba[1], 100);
  EXPECT_EQ(out.rgba[4 + 1], 75);  // (100 * 192 + 128) >> 8
  EXPECT_EQ(out.rgba[8 + 1], 25);
  EXPECT_EQ(out.rgba[12 + 1], 0);
}

TEST(ComposeView, EqualsThePerChannelFilterOnRandomFrames) {
  // compose_view filters two channels per 32-bit word; the arithmetic it must equal, channel by
  // channel: composite (c + ((255 - a) bq + 128) >> 8, bq = round(bg 256), clamped), then
  // (p0 (256 - w) + p1 w + 128) >> 8 across and the same down, with GL_LINEAR's taps.
  uint32_t seed = 12345;
  auto next = [&] { return seed = seed * 1664525u + 1013904223u; };
  const std::array<float, 3> bg{0.6f, 0.3f, 0.1f};
  for (auto [w, h, ow, oh] :
       {std::array<int, 4>{2, 1, 4, 1}, {7, 5, 23, 17}, {262, 227, 875, 756}, {31, 9, 32, 40}}) {
    ui::Frame8 f;
    f.reshape(w, h);
    for (size_t p = 0; p < size_t(w) * h; ++p) {
      const uint8_t a = uint8_t(next() >> 24);
      f.rgba[p * 4 + 3] = a;
      for (int c = 0; c < 3; ++c) f.rgba[p * 4 + size_t(c)] = uint8_t((next() >> 24) % (unsigned(a) + 1));  // premultiplied
    }
    ui::Frame8 out;
    std::vector<uint8_t> scratch;
    ui::compose_view(f, bg, ow, oh, out, scratch);
    ASSERT_EQ(out.width, ow);
    ASSERT_EQ(out.height, oh);
    // GL_LINEAR's taps: u = (x + 0.5) n / m - 0.5, clamped to the edge; weight in 1/256.
    auto taps = [](int n, int m) {
      std::vector<std::array<int, 3>> t(static_cast<size_t>(m));
      for (int x = 0; x < m; ++x) {
        const double u = std::clamp((x + 0.5) * n / m - 0.5, 0.0, double(n - 1));
        const int i0 = std::min(int(u), n - 1), i1 = std::min(i0 + 1, n - 1);
        t[size_t(x)] = {i0, i1, int(std::lround((u - i0) * 256))};
      }
      return t;
    };
    const auto tx = taps(w, ow), ty = taps(h, oh);
    int bq[3];
    for (int c = 0; c < 3; ++c) bq[c] = int(std::lround(double(bg[size_t(c)]) * 256));
    auto comp = [&](int x, int y, int c) {
      const uint8_t* p = &f.rgba[(size_t(y) * w + x) * 4];
      if (c == 3) return 255;
      return std::min(255, p[c] + (((255 - p[3]) * bq[c] + 128) >> 8));
    };
    auto across = [&](int x, int y, int c) {
      const auto& t = tx[size_t(x)];
      return (comp(t[0], y, c) * (256 - t[2]) + comp(t[1], y, c) * t[2] + 128) >> 8;
    };
    size_t bad = 0;
    for (int y = 0; y < oh; ++y)
      for (int x = 0; x < ow; ++x)
        for (int c = 0; c < 4; ++c) {
          const auto& t = ty[size_t(y)];
          const int want = (across(x, t[0], c) * (256 - t[2]) + across(x, t[1], c) * t[2] + 128) >> 8;
          bad += out.rgba[(size_t(y) * ow + x) * 4 + size_t(c)] != want;
        }
    EXPECT_EQ(bad, 0u) << w << "x" << h << " -> " << ow << "x" << oh;
  }
}

TEST_F(OsMesa, ShowViewMatchesTheGpuCompositeMagnifiedByGlLinear) {
  // What the viewer showed before: the GPU composite at the frame's size, magnified by GL's
  // bilinear filter (here a linear blit to the view's size, 2.5x, not a whole ratio). The CPU
  // path must give the same image within 2/255 (measured: 1/255; both round the composite, and
  // the CPU rounds each of its two filter passes to 8 bits).
  auto pv = std::make_shared<PreparedVolume>(make_builtin("nested-spheres"));
  Scene scene = make_scene(pv, default_tf(pv->volume()), Method::preint, 0.5, std::nullopt);
  OrbitParams orbit;
  orbit.azimuth_deg = 40, orbit.elevation_deg = 15, orbit.pan_y = 0.1;
  RenderOptions o;
  o.width = 40, o.height = 28;
  Frame f;
  render_frame(scene, orbit_camera(orbit, pv->volume().bounding_radius()), o, f);
  ui::Frame8 f8;
  ui::to_rgba8(f, f8);
  const std::array<float, 3> bg{0.6f, 0.3f, 0.1f};
  const int vw = 100, vh = 70;

  ui::FrameDisplay gpu;
  ASSERT_EQ(gpu.init(), "");
  gpu.show(f8, bg);
  GLuint fb[2] = {}, big = 0;
  gl::GenFramebuffers(2, fb);
  gl::GenTextures(1, &big);
  gl::BindTexture(GL_TEXTURE_2D, big);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, vw, vh, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fb[1]);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, big, 0);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fb[0]);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, gpu.texture(), 0);
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fb[0]);
  gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, fb[1]);
  gl::BlitFramebuffer(0, 0, o.width, o.height, 0, 0, vw, vh, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  std::vector<uint8_t> want(size_t(vw) * vh * 4);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fb[1]);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, vw, vh, GL_RGBA, GL_UNSIGNED_BYTE, want.data());
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);

  ui::FrameDisplay cpu;
  ASSERT_EQ(cpu.init(), "");
  cpu.show_view(f8, bg, vw, vh);
  ASSERT_EQ(cpu.width(), vw);
  ASSERT_EQ(cpu.height(), vh);
  const auto got = cpu.read_back();
  int worst = 0, varied = 0;
  for (size_t i = 0; i < size_t(vw) * vh; ++i) {
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(got[i * 4 + c]) - int(want[i * 4 + c])));
    varied += i > 0 && std::abs(int(want[i * 4]) - int(want[(i - 1) * 4])) > 8;
  }
  if (worst > 2) {
    Image8 expected{vw, vh, 3, {}};
    for (size_t i = 0; i < size_t(vw) * vh; ++i)
      for (int c = 0; c < 3; ++c) expected.pixels.push_back(want[i * 4 + c]);
    save_failure("display_show_view", expected, got, vw, vh);
  }
  EXPECT_LE(worst, 2) << "max channel difference in 1/255 steps";
  EXPECT_GT(varied, 50);  // an image with edges, not a flat colour

  // One texel per pixel: the composite alone, as the 8-bit GPU path (within 2/255 of the CPU's).
  cpu.show_view(f8, bg, o.width, o.height);
  const auto one = cpu.read_back();
  const Image8 expected = to_8bit(composite(f, bg));
  worst = 0;
  for (size_t i = 0; i < size_t(o.width) * o.height; ++i)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(one[i * 4 + c]) - int(expected.pixels[i * 3 + c])));
  EXPECT_LE(worst, 2);
  gl::DeleteFramebuffers(2, fb);
  gl::DeleteTextures(1, &big);
}
