// `tauview bench --scene interactive` on a small built-in volume at a tiny size: the JSON's
// shape (exactly the issue's keys, null where a figure does not apply) and the final image's
// identity with a full render. Not its speed.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

#include "bench_interactive.h"
#include "io/volume_io.h"
#include "json.h"
#include "test_util.h"

namespace tauview {
namespace {

const std::vector<std::string> kKeys = {"scenario",       "volume",         "tf",           "size",
                                        "fps_median",     "frame_ms_p50",   "frame_ms_p95", "frame_ms_p99",
                                        "scale_min",      "scale_median",   "latency_ms_p50", "latency_ms_p95",
                                        "first_refined_ms", "full_quality_ms", "final_identical", "psnr_median",
                                        "cancel_ms",      "table_ms_p50",   "table_ms_p95", "shade",
                                        "ambient",        "diffuse",        "specular",     "specular_power",
                                        "light",          "segment_lighting", "gradient_opacity"};

void check_shape(const Json& arr, const std::string& volume) {
  ASSERT_TRUE(arr.is_array());
  ASSERT_EQ(arr.items().size(), 3u);
  const char* scenarios[] = {"orbit", "tf-drag", "interrupt"};
  for (size_t i = 0; i < 3; ++i) {
    const Json& o = arr.items()[i];
    ASSERT_TRUE(o.is_object());
    std::vector<std::string> keys;
    for (const auto& m : o.members()) keys.push_back(m.first);
    EXPECT_EQ(keys, kKeys);
    EXPECT_EQ(o.find("scenario")->as_string(), scenarios[i]);
    EXPECT_EQ(o.find("volume")->as_string(), volume);
    ASSERT_TRUE(o.find("size")->is_array());
    EXPECT_EQ(o.find("size")->items()[0].as_number(), 48);
    EXPECT_EQ(o.find("size")->items()[1].as_number(), 40);
    ASSERT_TRUE(o.find("final_identical")->is_bool());
    EXPECT_TRUE(o.find("final_identical")->as_bool()) << scenarios[i];
    for (const char* k : {"fps_median", "frame_ms_p50", "scale_min", "latency_ms_p50", "full_quality_ms"})
      EXPECT_TRUE(o.find(k)->is_number()) << scenarios[i] << " " << k;
    const double smin = o.find("scale_min")->as_number();
    EXPECT_GT(smin, 0);
    EXPECT_LE(smin, o.find("scale_median")->as_number());
    EXPECT_LE(o.find("scale_median")->as_number(), 1);
    // Only the interrupted drag has a cancel (null otherwise, or when the refinement ended first).
    const Json* cancel = o.find("cancel_ms");
    if (i < 2) EXPECT_TRUE(cancel->is_null()) << scenarios[i];
    else EXPECT_TRUE(cancel->is_null() || cancel->as_number() >= 0);
    // Only the TF drag rebuilds tables per event.
    for (const char* k : {"table_ms_p50", "table_ms_p95"}) {
      if (i == 1) EXPECT_TRUE(o.find(k)->is_number() && o.find(k)->as_number() >= 0) << k;
      else EXPECT_TRUE(o.find(k)->is_null()) << scenarios[i] << " " << k;
    }
    ASSERT_TRUE(o.find("shade")->is_bool());
  }
}

bench::InteractiveConfig small_config() {
  bench::InteractiveConfig c;
  c.volumes.push_back({"spheres", "builtin:nested-spheres", {}, std::nullopt, 20.0});
  c.size = {48, 40};
  c.orbit_s = c.drag_s = 0.3, c.interrupt_s = 0.15;
  c.psnr_frames = 2;
  c.threads = 2;
  c.log = nullptr;
  return c;
}

TEST(BenchInteractive, JsonHasTheIssuesKeysPerScenario) {
  const std::vector<bench::InteractiveResult> r = bench::run_interactive_bench(small_config());
  const Json j = bench::interactive_json(r);
  check_shape(j, "spheres");
  for (const Json& o : j.items()) EXPECT_FALSE(o.find("shade")->as_bool());
  EXPECT_NE(bench::format_interactive_text(r).find("| spheres"), std::string::npos);
}

// The orbit's final image: the bench's, and one render of the same view (the orbit ends at
// azimuth 180, elevation 20) lit or not.
Frame orbit_end(bool lit, const Shading& sh) {
  auto pv = std::make_shared<PreparedVolume>(load_volume("builtin:nested-spheres", {}));
  const TransferFunction tf = default_tf(pv->volume());
  const Scene scene = make_scene(pv, tf, Method::preint_full, 0.5, 20.0, std::nullopt, 256, lit);
  OrbitParams o;
  o.azimuth_deg = 180, o.elevation_deg = 20;
  RenderOptions opts;
  opts.method = Method::preint_full;
  opts.width = 48, opts.height = 40;
  opts.layout = Layout::redundant;
  opts.nominal = false;
  opts.threads = 2;
  if (lit) opts.shading = sh;
  Frame f;
  Renderer(2).render(scene, orbit_camera(o, pv->volume().bounding_radius()), opts, f);
  return f;
}

TEST(BenchInteractive, LitRowsRenderLitAndSaySo) {
  // --shade lights every scenario: the rows carry "shade": true with the lighting's parameters,
  // every final image equals one full lit render, and the orbit's is the lit image of its last
  // view (an unlit one differs).
  bench::InteractiveConfig c = small_config();
  c.shading.on = true;
  c.shading.ambient = 0.3, c.shading.specular = 0.4, c.shading.specular_power = 20;
  c.layout = Layout::redundant;
  const std::vector<bench::InteractiveResult> r = bench::run_interactive_bench(c);
  const Json j = bench::interactive_json(r);
  check_shape(j, "spheres");
  for (const Json& o : j.items()) {
    EXPECT_TRUE(o.find("shade")->as_bool());
    EXPECT_EQ(o.find("ambient")->as_number(), 0.3);
    EXPECT_EQ(o.find("diffuse")->as_number(), 0.7);
    EXPECT_EQ(o.find("specular")->as_number(), 0.4);
    EXPECT_EQ(o.find("specular_power")->as_number(), 20);
    EXPECT_EQ(o.find("light")->as_string(), "head");
  }
  ASSERT_EQ(r[0].scenario, "orbit");
  ASSERT_TRUE(r[0].final_frame);
  const Frame lit = orbit_end(true, c.shading), unlit = orbit_end(false, c.shading);
  ASSERT_EQ(lit.rgba.size(), r[0].final_frame->rgba.size());
  EXPECT_EQ(r[0].final_frame->rgba, lit.rgba);
  EXPECT_NE(lit.rgba, unlit.rgba);
  EXPECT_NE(bench::format_interactive_text(r).find("lit: ambient 0.3, diffuse 0.7, specular 0.4, power 20"),
            std::string::npos);
}

TEST(BenchInteractive, CommandLineWritesTheInteractiveArray) {
  const test::RunResult r = test::run_tauview(
      "bench --scene interactive --volume builtin:nested-spheres --size 48x40 --threads 2 --json --quiet", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const Json j = Json::parse(r.out, "bench output");
  ASSERT_TRUE(j.find("interactive"));
  check_shape(*j.find("interactive"), "builtin:nested-spheres");
}

TEST(BenchInteractive, CommandLineLightsTheScenariosWithItsOptions) {
  // --shade with the lighting options, as render takes them (65b9de7 refused --shade: the scene
  // rendered unlit).
  const test::RunResult r = test::run_tauview(
      "bench --scene interactive --volume builtin:nested-spheres --size 48x40 --threads 2 --json --quiet --shade "
      "--ambient 0.25 --light fixed:30,10 --gradient-opacity 1,2",
      false);
  ASSERT_EQ(r.status, 0) << r.out;
  const Json j = Json::parse(r.out, "bench output");
  ASSERT_TRUE(j.find("interactive"));
  check_shape(*j.find("interactive"), "builtin:nested-spheres");
  for (const Json& o : j.find("interactive")->items()) {
    EXPECT_TRUE(o.find("shade")->as_bool());
    EXPECT_EQ(o.find("ambient")->as_number(), 0.25);
    EXPECT_EQ(o.find("light")->as_string(), "fixed:30,10");
    EXPECT_EQ(o.find("gradient_opacity")->as_string(), "1,2");
  }
}

}  // namespace
}  // namespace tauview
