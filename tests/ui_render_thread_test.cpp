// The viewer's render-thread machinery without GL: the UI thread edits a TF, bakes snapshots and
// submits them while the render thread renders and publishes. Run under TSan (label threads):
// there must be no data race between editing and rendering, and the newest request must win.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cmath>

#include "render_thread.h"
#include "scene_builder.h"
#include "test_util.h"
#include "tf_editor_model.h"
#include "volume_loader.h"

using namespace tauview;
using namespace tauview::ui;

namespace {

using test::spheres;

RenderRequest request(const BuiltScene& b, uint64_t tag, int size = 48) {
  RenderRequest r;
  r.scene = b.scene;
  r.camera = orbit_camera({}, b.scene->volume->volume().bounding_radius());
  r.options.width = r.options.height = size;
  r.options.threads = 2;
  r.options.isa = Isa::scalar;
  r.tag = tag;
  return r;
}

// Largest absolute difference between a published frame and a direct render of the same request.
double max_diff_to_direct(const PublishedFrame& p, const RenderRequest& r) {
  Frame direct;
  render_frame(*r.scene, r.camera, r.options, direct);
  EXPECT_EQ(p.frame->width, direct.width);
  double m = 0;
  for (size_t i = 0; i < direct.rgba.size(); ++i) m = std::max(m, double(std::abs(direct.rgba[i] - p.frame->rgba[i])));
  return m;
}

}  // namespace

TEST(RenderThread, PublishesTheRequestedFrame) {
  std::atomic<int> wakes{0};
  RenderThread rt([&] { wakes.fetch_add(1); });
  TfEditorModel m;
  m.set_tf(default_tf(spheres()->volume()), default_window(spheres()->volume()));
  BuiltScene b = build_scene(spheres(), m.to_tf(), {});
  EXPECT_GT(b.bake_us, 0.0);
  RenderRequest r = request(b, 7);
  rt.submit(r);
  ASSERT_TRUE(rt.wait_idle(60));
  PublishedFrame p = rt.latest();
  ASSERT_TRUE(p.frame);
  EXPECT_EQ(p.tag, 7u);
  EXPECT_EQ(p.serial, 1u);
  EXPECT_TRUE(p.error.empty());
  EXPECT_GT(p.stats.samples, 0u);
  EXPECT_EQ(wakes.load(), 1);
  // Deterministic renderer: the same request rendered directly gives the same image (exactly,
  // up to a float ulp to be safe across thread schedules).
  EXPECT_LE(max_diff_to_direct(p, r), 1e-6);
  // The centre ray hits the spheres: the frame is not empty.
  EXPECT_GT(p.frame->pixel(24, 24)[3], 0.05f);
}

TEST(RenderThread, EditsWhileRenderingNewestWinsNoRace) {
  RenderThread rt;
  TfEditorModel m;
  m.set_tf(default_tf(spheres()->volume()), default_window(spheres()->volume()));
  int idx = m.add_point(Channel::opacity, 120, 0.3);
  ASSERT_GT(idx, 0);
  RenderRequest last;
  uint64_t seen_serial = 0;
  for (int i = 0; i < 60; ++i) {
    // The UI thread edits its model and bakes a new snapshot while the worker reads older ones.
    m.move_point(Channel::opacity, idx, 100 + i, 0.05 + 0.01 * i, false);
    SceneParams sp;
    sp.threshold = (i % 3 == 0) ? std::optional<double>(20.0 + i) : std::nullopt;
    BuiltScene b = build_scene(spheres(), m.to_tf(), sp);
    last = request(b, uint64_t(i + 1), 40 + (i % 4) * 8);
    rt.submit(last);
    PublishedFrame p = rt.latest();  // read what is published, as the display does
    if (p.frame) {
      float sum = 0;
      for (float v : p.frame->rgba) sum += v;
      EXPECT_TRUE(std::isfinite(sum));
      EXPECT_GE(p.serial, seen_serial);
      seen_serial = p.serial;
    }
  }
  ASSERT_TRUE(rt.wait_idle(120));
  PublishedFrame p = rt.latest();
  ASSERT_TRUE(p.frame);
  EXPECT_EQ(p.tag, 60u);  // the newest request is the one on screen
  EXPECT_FALSE(rt.busy());
  EXPECT_LE(max_diff_to_direct(p, last), 1e-6);
}

TEST(RenderThread, CancelsTheFrameInFlight) {
  RenderThread rt;
  BuiltScene b = build_scene(spheres(), default_tf(spheres()->volume()), {});
  // A slow first request (the reference kernel at a fine step), then a quick one at once.
  RenderRequest slow = request(b, 1, 256);
  slow.options.method = Method::reference;
  slow.options.reference_step = 1.0 / 64;
  rt.submit(slow);
  RenderRequest quick = request(b, 2, 32);
  rt.submit(quick);
  ASSERT_TRUE(rt.wait_idle(120));
  PublishedFrame p = rt.latest();
  EXPECT_EQ(p.tag, 2u);
  // The slow frame was either cancelled at a tile boundary or replaced before it started: it
  // is never published, so exactly one frame was.
  EXPECT_EQ(p.serial, 1u);
  EXPECT_EQ(p.frame->width, 32);
}

TEST(RenderThread, ErrorsAreReportedAndTheLastFrameKept) {
  RenderThread rt;
  SceneParams one_d;
  one_d.method = Method::preint;  // baked without the 2D table
  BuiltScene b = build_scene(spheres(), default_tf(spheres()->volume()), one_d);
  rt.submit(request(b, 1));
  ASSERT_TRUE(rt.wait_idle(60));
  // preint-full needs the 2D table, which this scene was not baked with: the renderer throws.
  RenderRequest bad = request(b, 2);
  bad.options.method = Method::preint_full;
  rt.submit(bad);
  ASSERT_TRUE(rt.wait_idle(60));
  PublishedFrame p = rt.latest();
  EXPECT_FALSE(p.error.empty());
  ASSERT_TRUE(p.frame);
  EXPECT_EQ(p.frame->width, 48);
  // The next good frame clears the error.
  rt.submit(request(b, 3));
  ASSERT_TRUE(rt.wait_idle(60));
  EXPECT_TRUE(rt.latest().error.empty());
}

TEST(RenderThread, DestroyWhileRenderingDoesNotHang) {
  BuiltScene b = build_scene(spheres(), default_tf(spheres()->volume()), {});
  RenderThread rt;
  RenderRequest slow = request(b, 1, 256);
  slow.options.method = Method::reference;
  rt.submit(slow);
  // The destructor bumps the generation, so the frame in flight stops at its next tile.
}

TEST(VolumeLoader, LoadsInTheBackgroundAndReportsErrors) {
  VolumeLoader loader;
  loader.start("builtin:marschner-lobb", {});
  while (loader.loading()) std::this_thread::yield();
  auto r = loader.take();
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->volume);
  EXPECT_EQ(r->volume->histogram.size(), size_t(kHistogramBins));
  EXPECT_EQ(r->volume->volume->volume().dims[0], 64);
  EXPECT_FALSE(loader.take());
  loader.start("/nonexistent/file.raw", {});
  while (loader.loading()) std::this_thread::yield();
  r = loader.take();
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->volume);
  EXPECT_NE(r->error.find("/nonexistent/file.raw"), std::string::npos) << r->error;
}

TEST(VolumeLoader, WakesItsOwnerWhenTheResultIsReady) {
  // The viewer sleeps in its event loop until something wakes it: the loader's callback runs
  // once per load, with the result already there to take (loaded or failed), and not after
  // set_on_done({}).
  VolumeLoader loader;
  std::mutex m;
  std::condition_variable cv;
  int calls = 0;
  bool ready_when_called = false;
  loader.set_on_done([&] {
    std::lock_guard<std::mutex> lock(m);
    ++calls;
    ready_when_called = !loader.loading();
    cv.notify_all();
  });
  for (const char* spec : {"builtin:marschner-lobb", "/nonexistent/file.raw"}) {
    const int before = calls;
    loader.start(spec, {});
    {
      std::unique_lock<std::mutex> lock(m);
      ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(60), [&] { return calls == before + 1; })) << spec;
      EXPECT_TRUE(ready_when_called) << spec;
    }
    ASSERT_TRUE(loader.take()) << spec;
  }
  loader.set_on_done({});
  loader.start("builtin:marschner-lobb", {});
  while (loader.loading()) std::this_thread::yield();
  ASSERT_TRUE(loader.take());
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(calls, 2);
}

TEST(VolumeLoader, ProgressKeepsMovingAfterTheRead) {
  // The passes after the read (data window, histogram, default TF, prepare) each move the bar:
  // it never goes back, ends at 1, and reports at least four values above the read's share.
  std::vector<double> seen;
  const LoadedVolume v = load_for_viewer("builtin:marschner-lobb", {}, [&](double f) { seen.push_back(f); });
  ASSERT_TRUE(v.volume);
  ASSERT_FALSE(seen.empty());
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]) << i;
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_GE(std::count_if(seen.begin(), seen.end(), [](double f) { return f > 0.35; }), 4);
}

TEST(VolumeLoader, GuessesRawOptionsFromTheFileName) {
  RawOptions o;
  EXPECT_TRUE(guess_raw_options("/data/bonsai_256x256x128_uint16.raw.gz", o));
  ASSERT_TRUE(o.dims);
  EXPECT_EQ((*o.dims)[2], 128);
  EXPECT_EQ(o.type, SampleType::u16);
  RawOptions p;
  EXPECT_FALSE(guess_raw_options("/data/head.raw", p));
  EXPECT_FALSE(p.dims);
}

TEST(VolumeLoader, WindowHistogramCountsOnlyTheWindow) {
  // A 256 x 2 x 2 ramp: every value 0..255 appears exactly 4 times.
  Volume v = make_ramp_x({256, 2, 2}, 0, 255);
  auto full = window_histogram(v, {0, 255});
  ASSERT_EQ(full.size(), size_t(kHistogramBins));
  for (uint64_t c : full) EXPECT_EQ(c, 4u);
  // A narrow window of integer data: one bin per value (101 bins), nothing from outside.
  auto narrow = window_histogram(v, {100, 200});
  ASSERT_EQ(narrow.size(), 101u);
  for (uint64_t c : narrow) EXPECT_EQ(c, 4u);
  // A window wider than the data keeps every voxel once.
  auto wide = window_histogram(v, {-1000, 1000});
  ASSERT_EQ(wide.size(), size_t(kHistogramBins));
  uint64_t total = 0;
  for (uint64_t c : wide) total += c;
  EXPECT_EQ(total, v.voxel_count());
  // Non-integer data (a float32-like scale) gets equal bins however narrow the window.
  v.value_scale = 0.5;
  auto scaled = window_histogram(v, {10, 20});  // values 10, 10.5, ..., 20: 21 values
  ASSERT_EQ(scaled.size(), size_t(kHistogramBins));
  total = 0;
  for (uint64_t c : scaled) total += c;
  EXPECT_EQ(total, 21u * 4u);
}
