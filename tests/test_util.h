// Helpers shared by the renderer tests: scenes, rendering and image comparison with a
// documented metric (max per-channel absolute difference of premultiplied RGBA).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <sys/wait.h>

#include "io/image_io.h"
#include "render.h"
#include "volume.h"

namespace tauview::test {

// The methods that bake tables (every one but `reference`).
inline constexpr Method kTableMethods[] = {Method::standard, Method::preint, Method::preint_simple,
                                           Method::preint_exact, Method::preint_full};

// One scalar thread, ERT off: the deterministic baseline the known-answer tests compare with.
inline RenderOptions scalar_options(Method m, int w, int h) {
  RenderOptions o;
  o.method = m;
  o.width = w, o.height = h;
  o.ert = 0;
  o.isa = Isa::scalar;
  o.threads = 1;
  return o;
}

// Camera on +z looking down -z, orthographic, framing the whole bounding sphere.
inline Camera ortho_z(double radius) {
  OrbitParams p;
  p.ortho = true;
  return orbit_camera(p, radius);
}

// An 8-bit volume stored as uint16 (value = stored / 257, so the same TF applies), with a small
// pattern (i % period) * step in the low bits so the 16-bit paths see values 8 bits cannot hold.
inline Volume to_u16(const Volume& v8, int period, int step) {
  Volume v = v8;
  v.is16 = true;
  v.source_type = SampleType::u16;
  v.data16.resize(v8.data8.size());
  for (size_t i = 0; i < v8.data8.size(); ++i)
    v.data16[i] = uint16_t(v8.data8[i] * 257 + int(i % size_t(period)) * step);
  v.data8.clear();
  v.value_scale = 1.0 / 257.0;
  return v;
}

inline std::shared_ptr<const PreparedVolume> prepare(Volume v) {
  return std::make_shared<PreparedVolume>(std::move(v));
}

// builtin:nested-spheres, prepared once per test binary.
inline std::shared_ptr<const PreparedVolume> spheres() {
  static const auto v = std::make_shared<const PreparedVolume>(make_builtin("nested-spheres"));
  return v;
}

// A TF with constant opacity a and colour (r, g, b) over the whole range.
inline TransferFunction constant_tf(double a, double r = 1, double g = 0.5, double b = 0.25) {
  TransferFunction tf;
  tf.opacity = {{0, a}, {255, a}};
  tf.color = {{0, r, g, b}, {255, r, g, b}};
  return tf;
}

inline Frame render(const Scene& s, const Camera& cam, RenderOptions o) {
  Frame f;
  Renderer r(o.threads);
  r.render(s, cam, o, f);
  return f;
}

struct Diff {
  float max = 0;
  double rmse = 0;
};

inline Diff compare(const Frame& a, const Frame& b) {
  Diff d;
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.rgba.size() != b.rgba.size()) return {1e9f, 1e9};
  double sum = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    float e = std::abs(a.rgba[i] - b.rgba[i]);
    if (!(e == e)) e = 1e9f;  // NaN
    d.max = std::max(d.max, e);
    sum += double(e) * e;
  }
  d.rmse = std::sqrt(sum / double(a.rgba.size()));
  return d;
}

inline bool identical(const Frame& a, const Frame& b) {
  return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

// On failure, writes the two images and an amplified difference next to the test output.
inline void write_failure_images(const std::string& name, const Frame& got, const Frame& want) {
  std::filesystem::create_directories(TAUVIEW_TEST_OUTPUT_DIR);
  std::string base = std::string(TAUVIEW_TEST_OUTPUT_DIR) + "/" + name;
  write_png(base + "_rendered.png", to_8bit(composite(got, {0, 0, 0})));
  write_png(base + "_reference.png", to_8bit(composite(want, {0, 0, 0})));
  Frame diff = got;
  for (size_t i = 0; i < diff.rgba.size(); ++i) diff.rgba[i] = std::min(1.0f, 10.0f * std::abs(got.rgba[i] - want.rgba[i]));
  for (size_t i = 3; i < diff.rgba.size(); i += 4) diff.rgba[i] = 1;
  write_png(base + "_diff.png", to_8bit(composite(diff, {0, 0, 0})));
}

// ../shared/REL: true when it exists. Callers skip with GTEST_SKIP() and a message saying what
// is absent (ctest then reports the test as skipped). With TAUVIEW_REQUIRE_SHARED=1 in the
// environment (CI sets it: .ci/run) an absent file is a failure instead of a skip.
inline bool shared_file(const std::string& rel, std::string& path) {
  path = std::string(TAUVIEW_SHARED_DIR) + "/" + rel;
  if (std::filesystem::exists(path)) return true;
  const char* req = std::getenv("TAUVIEW_REQUIRE_SHARED");
  if (req && std::string(req) == "1") ADD_FAILURE() << path << " is absent and TAUVIEW_REQUIRE_SHARED=1";
  return false;
}

#ifdef TAUVIEW_EXE
struct RunResult {
  int status = -1;   // the exit status, -1 when the process did not exit normally
  std::string out;   // stdout (and stderr with merge_stderr)
};

// Runs the tauview executable with ARGS (a shell command line); stderr is dropped unless
// merge_stderr.
inline RunResult run_tauview(const std::string& args, bool merge_stderr = true) {
  std::string cmd = std::string("\"") + TAUVIEW_EXE + "\" " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
#endif

}  // namespace tauview::test
