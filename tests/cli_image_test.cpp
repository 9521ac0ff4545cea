// `tauview render` as a user runs it, checked on the image it writes (not only the exit code):
// a constant slab whose colour has a closed form, raw files whose name gives dims and type, and
// the shared neghip volume when ../shared has it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "image_read.h"
#include "io/image_io.h"
#include "io/volume_io.h"
#include "test_util.h"

namespace tauview {
namespace {

using test::RunResult;
using test::run_tauview;

std::string out_dir() {
  std::string d = std::string(TAUVIEW_TEST_OUTPUT_DIR) + "/cli_image";
  std::filesystem::create_directories(d);
  return d;
}

void write_file(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// A constant TF: opacity a per unit distance, colour (1, 0.5, 0.25).
std::string constant_tf(const std::string& dir, double a) {
  std::string path = dir + "/constant.json";
  std::ofstream(path) << "{\"unit_distance\": 1, \"opacity\": [[0, " << a << "], [65535, " << a
                      << "]], \"color\": [[0, 1, 0.5, 0.25], [65535, 1, 0.5, 0.25]]}";
  return path;
}

// A 9 x 9 x 9 volume of one value seen head-on through an orthographic camera: every ray that
// hits the box crosses L = 8 world units of constant material (a = 0.2 per unit, tau = -ln 0.8).
// Over black, standard, preint-full and reference give c (1 - exp(-tau L)) = c (1 - 0.8^8);
// preint-exact takes eq. (2)'s colour without self-attenuation, c x per segment of
// x = tau d, so c x (1 - exp(-tau L)) / (1 - exp(-x)) (5.7% brighter at d = 0.5). The dims and
// type come from the file name. Tolerance 2e-3: the PFM keeps floats; the tables are exact for
// a constant TF up to float rounding.
TEST(CliImage, ConstantSlabColourFromANamedRawFile) {
  const std::string d = out_dir();
  const std::string vol = d + "/slab_9x9x9_uint8.raw";
  write_file(vol, std::vector<uint8_t>(729, 100));
  const std::string tf = constant_tf(d, 0.2);
  const double tau = -std::log(0.8), step = 0.5, x = tau * step;
  const double alpha = 1 - std::exp(-tau * 8);
  for (const char* method : {"standard", "preint-exact", "preint-full", "reference"}) {
    const double want = std::string(method) == "preint-exact" ? x * alpha / (1 - std::exp(-x)) : alpha;
    const std::string img = d + "/slab_" + method + ".pfm";
    RunResult r = run_tauview("render " + vol + " --tf " + tf + " --method " + method +
                              " --ortho --azimuth 0 --elevation 0 --ert 0 --step 0.5 --size 33 -o " + img);
    ASSERT_EQ(r.status, 0) << r.out;
    ImageF f = read_pfm(img);
    ASSERT_EQ(f.width, 33);
    ASSERT_EQ(f.height, 33);
    auto at = [&](int px, int py, int c) { return f.rgb[size_t(3 * (py * f.width + px) + c)]; };
    // Inside the box's projection (half-width 4 of the bounding sphere's 6.93).
    for (auto [px, py] : {std::pair{16, 16}, {10, 20}, {22, 12}}) {
      EXPECT_NEAR(at(px, py, 0), 1.0 * want, 2e-3) << method << " at " << px << "," << py;
      EXPECT_NEAR(at(px, py, 1), 0.5 * want, 2e-3) << method;
      EXPECT_NEAR(at(px, py, 2), 0.25 * want, 2e-3) << method;
    }
    // Corners: outside the box, the black background.
    EXPECT_EQ(at(0, 0, 0), 0.0f) << method;
    EXPECT_EQ(at(32, 32, 2), 0.0f) << method;
  }
}

// A uint16 name: dims and type from the name (16-bit samples, so --type uint8 would not fit the
// size); `info` reads them too.
TEST(CliImage, Uint16NameGivesDimsAndType) {
  const std::string d = out_dir();
  const std::string vol = d + "/ramp_4x3x2_uint16.raw";
  std::vector<uint8_t> bytes;
  for (int i = 0; i < 24; ++i) bytes.push_back(uint8_t(i * 100)), bytes.push_back(uint8_t(i));
  write_file(vol, bytes);
  RunResult r = run_tauview("info " + vol);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("dims      4 x 3 x 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("type      uint16"), std::string::npos) << r.out;
  r = run_tauview("render " + vol + " --size 8 -o " + d + "/ramp16.png");
  EXPECT_EQ(r.status, 0) << r.out;
  // Explicit options win over the name: these dims do not match the file's 48 bytes.
  r = run_tauview("info " + vol + " --dims 2,2,2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("expects 8 bytes"), std::string::npos) << r.out;
  // A name that promises more than the file holds is the usual one-line size error.
  const std::string short_vol = d + "/short_4x4x4_uint8.raw";
  write_file(short_vol, std::vector<uint8_t>(10, 1));
  r = run_tauview("render " + short_vol + " -o " + d + "/x.png");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out.rfind("tauview: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("expects 64 bytes, the file has 10"), std::string::npos) << r.out;
}

// The first thing a new user tries, on the shared data set.
TEST(CliImage, SharedNeghipRendersWithoutDims) {
  std::string vol;
  if (!test::shared_file("data/neghip_64x64x64_uint8.raw", vol)) GTEST_SKIP() << vol << " is absent";
  const std::string img = out_dir() + "/neghip.png";
  RunResult r = run_tauview("render " + vol + " --size 64 -o " + img);
  ASSERT_EQ(r.status, 0) << r.out;
  Image8 png = read_png(img);
  ASSERT_EQ(png.width, 64);
  int lit = 0;
  for (uint8_t v : png.pixels) lit += v > 0;
  EXPECT_GT(lit, 100) << "an empty image";
  EXPECT_EQ(png.pixels[0], 0) << "the corner is background";
  // `info` reads the dims from the name too.
  r = run_tauview("info " + vol);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("dims      64 x 64 x 64"), std::string::npos) << r.out;
}

// The paper's Table 1 scene through the command line (explicit dims, type, TF, threshold, step
// and camera) is the library's render of the same scene: the PFM holds the float RGB over black,
// compared to 1e-6 (the same kernels on the same ISA; the bound only leaves room for the PFM's
// float round trip, which is exact).
TEST(CliImage, SharedTable1SceneIsTheLibrarysRender) {
  std::string vol, tf_path;
  if (!test::shared_file("data/neghip_64x64x64_uint8.raw", vol)) GTEST_SKIP() << vol << " is absent";
  if (!test::shared_file("tf/table1.json", tf_path)) GTEST_SKIP() << tf_path << " is absent";
  const std::string img = out_dir() + "/neghip_table1.pfm";
  RunResult r = run_tauview("render " + vol + " --dims 64,64,64 --type uint8 --tf " + tf_path +
                            " --method preint --threshold 32 --step 0.9 --elevation 20 --size 48x40 -o " + img);
  ASSERT_EQ(r.status, 0) << r.out;
  const ImageF got = read_pfm(img);
  RawOptions ro;
  ro.dims = std::array<int64_t, 3>{64, 64, 64};
  const auto pv = test::prepare(load_volume(vol, ro));
  Scene s = make_scene(pv, load_tf(tf_path), Method::preint, 0.9, 32.0);
  OrbitParams p;
  p.elevation_deg = 20;
  RenderOptions o;
  o.method = Method::preint;
  o.width = 48, o.height = 40;
  const ImageF want = composite(test::render(s, orbit_camera(p, pv->volume().bounding_radius()), o), {0, 0, 0});
  ASSERT_EQ(got.width, want.width);
  ASSERT_EQ(got.height, want.height);
  double worst = 0, sum = 0;
  for (size_t i = 0; i < want.rgb.size(); ++i) {
    worst = std::max(worst, double(std::abs(got.rgb[i] - want.rgb[i])));
    sum += want.rgb[i];
  }
  EXPECT_LE(worst, 1e-6);
  EXPECT_GT(sum, 50.0) << "the scene renders (nearly) empty";
}

}  // namespace
}  // namespace tauview
