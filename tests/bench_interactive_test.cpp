// `tauview bench --scene interactive` on a small built-in volume at a tiny size: the JSON's
// shape (exactly the issue's keys, null where a figure does not apply) and the final image's
// identity with a full render. Not its speed.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

#include "bench_interactive.h"
#include "json.h"
#include "test_util.h"

namespace tauview {
namespace {

const std::vector<std::string> kKeys = {"scenario",       "volume",         "tf",           "size",
                                        "fps_median",     "frame_ms_p50",   "frame_ms_p95", "frame_ms_p99",
                                        "scale_min",      "scale_median",   "latency_ms_p50", "latency_ms_p95",
                                        "first_refined_ms", "full_quality_ms", "final_identical", "psnr_median",
                                        "cancel_ms"};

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
  }
}

TEST(BenchInteractive, JsonHasTheIssuesKeysPerScenario) {
  bench::InteractiveConfig c;
  c.volumes.push_back({"spheres", "builtin:nested-spheres", {}, std::nullopt, 20.0});
  c.size = {48, 40};
  c.orbit_s = c.drag_s = 0.3, c.interrupt_s = 0.15;
  c.psnr_frames = 2;
  c.threads = 2;
  c.log = nullptr;
  const std::vector<bench::InteractiveResult> r = bench::run_interactive_bench(c);
  check_shape(bench::interactive_json(r), "spheres");
  EXPECT_NE(bench::format_interactive_text(r).find("| spheres"), std::string::npos);
}

TEST(BenchInteractive, CommandLineWritesTheInteractiveArray) {
  const test::RunResult r = test::run_tauview(
      "bench --scene interactive --volume builtin:nested-spheres --size 48x40 --threads 2 --json --quiet", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const Json j = Json::parse(r.out, "bench output");
  ASSERT_TRUE(j.find("interactive"));
  check_shape(*j.find("interactive"), "builtin:nested-spheres");
}

TEST(BenchInteractive, ShadingIsRefusedNotIgnored) {
  // The scene renders unlit: --shade must fail with one line, not print unlit figures.
  for (const char* opt : {"--shade", "--gradient-opacity 1,2"}) {
    const test::RunResult r = test::run_tauview(
        std::string("bench --scene interactive --volume builtin:nested-spheres --size 48x40 --quiet ") + opt, true);
    EXPECT_NE(r.status, 0) << opt;
    EXPECT_NE(r.out.find("renders unlit"), std::string::npos) << opt << ": " << r.out;
  }
}

}  // namespace
}  // namespace tauview
