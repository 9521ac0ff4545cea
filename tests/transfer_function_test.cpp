#include "transfer_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "error.h"
#include "json.h"
#include "test_util.h"
#include "volume.h"

namespace tauview {
namespace {

TEST(TransferFunction, TauFromAccumulatedOpacity) {
  // a is the opacity over unit_distance: tau = -ln(1 - a) / unit_distance.
  EXPECT_NEAR(tau_from_opacity(0.5, 1.0), std::log(2.0), 1e-15);
  EXPECT_NEAR(tau_from_opacity(0.5, 2.0), std::log(2.0) / 2, 1e-15);
  EXPECT_NEAR(opacity_from_tau(tau_from_opacity(0.3, 0.7), 0.7), 0.3, 1e-15);
}

TEST(TransferFunction, InterpolatesTauLinearlyAndIsConstantBeyondTheEnds) {
  TransferFunction tf;
  tf.opacity = {{10, 0.0}, {20, 0.5}};
  tf.color = {{0, 0, 0, 0}, {100, 1, 0.5, 0}};
  double t20 = std::log(2.0);
  EXPECT_EQ(tf.tau(0), 0.0);
  EXPECT_EQ(tf.tau(10), 0.0);
  EXPECT_NEAR(tf.tau(15), t20 / 2, 1e-15);  // tau, not opacity, is interpolated
  EXPECT_NEAR(tf.tau(20), t20, 1e-15);
  EXPECT_NEAR(tf.tau(1000), t20, 1e-15);
  auto c = tf.rgb(25);
  EXPECT_NEAR(c[0], 0.25, 1e-15);
  EXPECT_NEAR(c[1], 0.125, 1e-15);
  EXPECT_EQ(tf.rgb(-5)[0], 0.0);
  EXPECT_EQ(tf.rgb(500)[0], 1.0);
}

TEST(TransferFunction, ReadsTheSharedBenchmarkFiles) {
  std::string path;
  if (!test::shared_file("tf/table1.json", path)) GTEST_SKIP() << path << " is absent";
  TransferFunction tf = load_tf(path);
  EXPECT_EQ(tf.opacity.size(), 8u);
  EXPECT_EQ(tf.color.size(), 5u);
  EXPECT_EQ(tf.tau(40), 0.0);
  EXPECT_NEAR(tf.tau(60), -std::log(1 - 0.35), 1e-12);
}

TEST(TransferFunction, JsonRoundTrip) {
  TransferFunction tf;
  tf.unit_distance = 2.5;
  tf.opacity = {{0, 0}, {31.5, 0.125}, {255, 0.75}};
  tf.color = {{0, 0.1, 0.2, 0.3}, {255, 1, 0.9, 0.8}};
  EXPECT_EQ(parse_tf(tf_to_json(tf).dump(), "rt"), tf);
  auto dir = std::filesystem::temp_directory_path() / "tauview_tf_test.json";
  save_tf(tf, dir.string());
  EXPECT_EQ(load_tf(dir.string()), tf);
  std::filesystem::remove(dir);
}

void expect_error(const std::string& text, const std::string& fragment) {
  try {
    parse_tf(text, "bad.json");
    ADD_FAILURE() << "no error for " << text;
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_EQ(m.rfind("bad.json: ", 0), 0u) << m;
    EXPECT_NE(m.find(fragment), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
}

TEST(TransferFunction, MalformedFilesNameTheProblem) {
  const std::string color = R"("color": [[0, 1, 1, 1]])";
  expect_error(R"({"opacity": [[0, 1.0]], )" + color + "}", "must be in [0, 1)");
  expect_error(R"({"opacity": [[0, -0.1]], )" + color + "}", "must be in [0, 1)");
  expect_error(R"({"opacity": [[10, 0.1], [5, 0.2]], )" + color + "}", "strictly increasing");
  expect_error(R"({"opacity": [[10, 0.1], [10, 0.2]], )" + color + "}", "duplicates");
  expect_error(R"({"opacity": [], )" + color + "}", "no points");
  expect_error(R"({"opacity": [[0, 0.1]], "color": []})", "no points");
  expect_error(R"({"opacity": [[0, 0.1]]})", "missing \"color\"");
  expect_error(R"({"opacity": [[0]], )" + color + "}", "array of 2 numbers");
  expect_error(R"({"opacity": [[0, "x"]], )" + color + "}", "non-number");
  expect_error(R"({"opacity": [[0, 0.1]], "color": [[0, 2, 0, 0]]})", "outside [0, 1]");
  expect_error(R"({"unit_distance": 0, "opacity": [[0, 0.1]], )" + color + "}", "unit_distance");
  expect_error(R"({"opacity": [[0, 0.1]], )" + color, "JSON syntax error");
  expect_error("[]", "must be a JSON object");
  expect_error(R"({"opacity": [[0, 1e400]], )" + color + "}", "JSON syntax error");
}

TEST(TransferFunction, DefaultIsValidAndShowsSomething) {
  for (const std::string& name : builtin_names()) {
    Volume v = make_builtin(name);
    TransferFunction tf = default_tf(v);
    EXPECT_NO_THROW(tf.validate(name));
    ValueRange r = value_range(v);
    // Transparent at the minimum, opaque somewhere in the range.
    EXPECT_EQ(tf.tau(r.min), 0.0) << name;
    EXPECT_GT(tf.tau(r.max), 0.1) << name;
  }
}

// A two-class volume: background voxels around bg (noise +-bg_noise), a ball of structure
// voxels around fg (+-fg_noise) filling `fraction` of the box; deterministic noise.
Volume two_class(bool is16, double bg, double bg_noise, double fg, double fg_noise, double fraction) {
  Volume v;
  v.dims = {40, 40, 40};
  v.is16 = is16;
  const size_t n = v.voxel_count();
  if (is16) v.data16.resize(n); else v.data8.resize(n);
  const double R = std::cbrt(fraction * 40 * 40 * 40 * 3 / (4 * M_PI));
  uint32_t rng = 12345;
  auto noise = [&] {  // in [-1, 1], roughly triangular
    rng = rng * 1664525u + 1013904223u;
    double a = (rng >> 8) / double(1 << 24);
    rng = rng * 1664525u + 1013904223u;
    return a + (rng >> 8) / double(1 << 24) - 1.0;
  };
  for (int z = 0; z < 40; ++z)
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        double r = std::sqrt((x - 19.5) * (x - 19.5) + (y - 19.5) * (y - 19.5) + (z - 19.5) * (z - 19.5));
        double val = r < R ? fg + fg_noise * noise() : bg + bg_noise * noise();
        val = std::clamp(std::round(val), 0.0, is16 ? 65535.0 : 255.0);
        if (is16) v.data16[v.index(x, y, z)] = uint16_t(val); else v.data8[v.index(x, y, z)] = uint8_t(val);
      }
  return v;
}

TEST(DefaultTf, OtsuSeparatesTwoClasses) {
  // The histogram of two boxes of counts: the split lies in the gap between them.
  std::vector<uint64_t> h(256, 0);
  for (int i = 10; i < 30; ++i) h[size_t(i)] = 1000;
  for (int i = 150; i < 170; ++i) h[size_t(i)] = 30;
  int t = otsu_split(h);
  EXPECT_GE(t, 30);
  EXPECT_LE(t, 150);
}

TEST(DefaultTf, BackgroundIsEmptyAndStructureIsNot) {
  struct Case {
    const char* what;
    bool is16;
    double bg, bg_noise, fg, fg_noise, fraction;
  };
  // Dark background (CT air, microscopy), 8 and 16 bit, a small and a large structure, and a
  // bright background (a dark object in light).
  for (const Case& c : {Case{"ct-like u8", false, 12, 10, 140, 30, 0.2}, Case{"sparse u8", false, 5, 5, 200, 20, 0.02},
                        Case{"ct-like u16", true, 100, 80, 2400, 600, 0.3}, Case{"bright bg u8", false, 220, 12, 60, 20, 0.1}}) {
    Volume v = two_class(c.is16, c.bg, c.bg_noise, c.fg, c.fg_noise, c.fraction);
    TransferFunction tf = default_tf(v);
    EXPECT_NO_THROW(tf.validate(c.what));
    DefaultTfSplit d = default_tf_split(v);
    EXPECT_EQ(d.bright_background, c.bg > c.fg) << c.what;
    // Every background value (noise included) is transparent; every structure value but the
    // faint edge of the ramp is visible.
    for (double s = c.bg - c.bg_noise; s <= c.bg + c.bg_noise; s += 1)
      EXPECT_EQ(tf.tau(s), 0.0) << c.what << " background value " << s;
    const double lo = c.fg - 0.8 * c.fg_noise, hi = c.fg + 0.8 * c.fg_noise;
    for (double s = lo; s <= hi; s += (hi - lo) / 16)
      EXPECT_GT(tf.tau(s), 0.0) << c.what << " structure value " << s;
    // The split lies between the classes.
    EXPECT_GT(d.threshold, std::min(c.bg, c.fg) + (c.bg < c.fg ? c.bg_noise : c.fg_noise) * 0.5) << c.what;
    EXPECT_LT(d.threshold, std::max(c.bg, c.fg) - (c.bg < c.fg ? c.fg_noise : c.bg_noise) * 0.5) << c.what;
  }
}

TEST(TransferFunction, MissingFileIsAnError) {
  EXPECT_THROW(load_tf("/nonexistent/tf.json"), Error);
}

}  // namespace
}  // namespace tauview
