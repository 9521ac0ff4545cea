// The interactive render loop (ui/render_loop.h) with the real renderer on a small built-in
// volume: refinement's final image equals one full render to the bit (memcmp), every shown
// refinement image has at least the exact pixels of the one before, input cancels refinement
// and goes back to governed frames, the governor's off switch, and the refinement plan.
// Threaded (label threads: runs under TSan). Speed is not asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "frame_pool.h"
#include "refinement.h"
#include "render_loop.h"
#include "scene_builder.h"
#include "test_util.h"

using namespace tauview;
using namespace tauview::ui;

namespace {

// Every published frame, in order (the loop's thread appends through on_publish).
struct Recorder {
  std::mutex mutex;
  std::vector<DisplayFrame> frames;
  std::atomic<RenderLoop*> loop{nullptr};
  void on_publish() {
    RenderLoop* l = loop.load();
    if (!l) return;
    DisplayFrame f = l->latest();
    std::lock_guard<std::mutex> lock(mutex);
    frames.push_back(std::move(f));
  }
  std::vector<DisplayFrame> take() {
    std::lock_guard<std::mutex> lock(mutex);
    return std::move(frames);
  }
};

ViewState view_of(const BuiltScene& b, int w, int h, double azimuth, Method method = Method::preint) {
  ViewState v;
  v.scene = b.scene;
  OrbitParams o;
  o.azimuth_deg = azimuth, o.elevation_deg = 15;
  v.camera = orbit_camera(o, b.scene->volume->volume().bounding_radius());
  v.options.threads = 2;
  v.options.method = method;
  v.view_w = w, v.view_h = h;
  return v;
}

BuiltScene spheres_scene(Method m = Method::preint) {
  SceneParams p;
  p.method = m;
  p.threshold = 20.0;
  return build_scene(test::spheres(), default_tf(test::spheres()->volume()), p);
}

Frame reference_of(const ViewState& v) {
  RenderOptions o = v.options;
  o.width = v.view_w, o.height = v.view_h;
  Frame f;
  Renderer r(2);
  r.render(*v.scene, v.camera, o, f);
  return f;
}

// Pixels of a full-size image equal to the reference's to the bit.
size_t exact_pixels(const Frame& got, const Frame& ref) {
  if (got.width != ref.width || got.height != ref.height) return 0;
  size_t n = 0;
  for (size_t p = 0; p < size_t(ref.width) * ref.height; ++p)
    n += std::memcmp(&got.rgba[p * 4], &ref.rgba[p * 4], 4 * sizeof(float)) == 0;
  return n;
}

// A renderer that does not render: every pixel (0.25, 0.5, 0.75, 1), the frame sized as
// Renderer::render sizes it (a lattice chunk's compact frame). With `block` set, the next call
// stays in flight until its token is cancelled (20 s at most: the test then fails), so a test
// can act on a frame in flight without depending on timing.
struct BlockingFake {
  std::mutex m;
  std::condition_variable cv;
  bool block = false, blocked = false, saw_cancel = false;
  const CancelToken* token = nullptr;  // the blocked call's (valid while blocked)
  std::vector<LatticeChunk> calls;     // what each call rendered
  RenderStats render(const Scene&, const Camera&, const RenderOptions& o, Frame& out, const CancelToken* cancel) {
    RenderStats st;
    std::unique_lock<std::mutex> lock(m);
    calls.push_back({o.lattice_stride, o.lattice_x, o.lattice_y, o.lattice_row0, o.lattice_rows});
    if (block) {
      block = false, blocked = true, token = cancel;
      cv.notify_all();
      lock.unlock();
      for (int i = 0; i < 20000 && !(cancel && cancel->cancelled()); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      lock.lock();
      blocked = false, token = nullptr;
      saw_cancel = st.cancelled = cancel && cancel->cancelled();
      cv.notify_all();
      if (st.cancelled) return st;
    }
    const LatticeChunk c{o.lattice_stride, o.lattice_x, o.lattice_y, o.lattice_row0, o.lattice_rows};
    out.resize(c.width(o.width), c.height(o.height));
    for (size_t i = 0; i < out.rgba.size(); ++i) out.rgba[i] = float(i % 4 + 1) / 4.0f;
    return st;
  }
  bool wait_blocked(bool want) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, std::chrono::seconds(20), [&] { return blocked == want; });
  }
  // Whether the blocked call's token is cancelled now (false when no call is blocked).
  bool blocked_and_cancelled() {
    std::lock_guard<std::mutex> lock(m);  // the call cannot return while this is held
    return blocked && token && token->cancelled();
  }
};

}  // namespace

TEST(RefinementPlan, BaseGridThenBandsCoverEveryPixel) {
  for (auto [w, h] : {std::pair{61, 47}, {8, 8}, {875, 756}}) {
    CostModel slow;  // 2 s for the full 875x756 image: bands of one tile row
    slow.add(1000, 3.0), slow.add(4000, 12.0);
    CostModel medium;  // 66 ms: two bands of 400 rows
    medium.add(1000, 0.1), medium.add(4000, 0.4);
    CostModel fast;  // 6.6 ms: one render of the whole image
    fast.add(1000, 0.01), fast.add(4000, 0.04);
    for (const CostModel* m : std::vector<const CostModel*>{&slow, &medium, &fast, nullptr}) {
      const CostModel none;
      const CostModel& band = m ? *m : none;
      const std::vector<LatticeChunk> plan = plan_refinement(w, h, band, band, 35);
      std::vector<int> hits(size_t(w) * h, 0);
      for (const LatticeChunk& c : plan)
        for (int j = 0; j < c.height(h); ++j)
          for (int i = 0; i < c.width(w); ++i) ++hits[size_t(c.y + c.stride * (c.row0 + j)) * w + c.x + c.stride * i];
      if (m == &fast || (m == &medium && w < 875)) {
        EXPECT_EQ(plan_refinement(w, h, band, band, 35, 50).size(), 1u);
      }
      if (m && m->predict(double(w) * h) <= 35) {
        ASSERT_EQ(plan.size(), 1u);
        EXPECT_EQ(plan[0].stride, 1);
        EXPECT_EQ(plan[0].height(h), h);
        for (int n : hits) ASSERT_EQ(n, 1);
        continue;
      }
      EXPECT_GE(plan.front().stride, 4);
      // Then bands of stride 1, top to bottom, whole tile rows (but the last), each predicted
      // within the chunk when a tile row is.
      int next_row = 0;
      for (size_t k = 1; k < plan.size(); ++k) {
        const LatticeChunk& c = plan[k];
        EXPECT_EQ(c.stride, 1);
        EXPECT_EQ(c.row0, next_row);
        if (k + 1 < plan.size()) {
          EXPECT_EQ(c.height(h) % kBandRowMultiple, 0);
        }
        if (m && c.height(h) > kBandRowMultiple) {
          EXPECT_LE(m->predict(double(w) * c.height(h)), 35.0);
        }
        next_row += c.height(h);
      }
      EXPECT_EQ(next_row, h);
      if (m == &medium && w == 875) {
        // 66 ms: more than a chunk, and more than the 50 ms one whole render may take.
        EXPECT_EQ(plan_refinement(w, h, band, band, 35, 50).size(), 3u);
        EXPECT_EQ(plan.size(), 3u) << "the base grid and two bands";
      }
      // Every pixel once, the base grid's twice.
      const int g = plan.front().stride;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) ASSERT_EQ(hits[size_t(y) * w + x], x % g == 0 && y % g == 0 ? 2 : 1) << x << "," << y;
    }
  }
}

TEST(RefinementPlan, TheFirstViewIsACoarseGridThenOneWholeRender) {
  // No cost model: a stride-8 grid to show, then the whole image in one render (not bands
  // sized by a guess).
  const std::vector<LatticeChunk> plan = plan_refinement(875, 756, CostModel(), CostModel(), 35, 50);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].stride, kMaxLatticeStride);
  EXPECT_EQ(plan[1].stride, 1);
  EXPECT_EQ(plan[1].row0, 0);
  EXPECT_EQ(plan[1].height(756), 756);
  EXPECT_EQ(plan[1].width(875), 875);
}

TEST(RenderLoop, TheFirstViewIsOneGridImageThenOneWholeRender) {
  BlockingFake fake;
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); },
                  [&](const Scene& s, const Camera& c, const RenderOptions& o, Frame& f, const CancelToken* t) {
                    return fake.render(s, c, o, f, t);
                  });
  rec.loop = &loop;
  ViewState v = view_of(spheres_scene(), 120, 96, 0);
  v.tag = 3;
  loop.set_view(v);
  ASSERT_TRUE(loop.wait_final(20));
  const std::vector<DisplayFrame> frames = rec.take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].pass, Pass::refine);
  EXPECT_NEAR(frames[0].exact_fraction, (15.0 * 12) / (120 * 96), 1e-12);
  EXPECT_EQ(frames[1].pass, Pass::final);
  std::lock_guard<std::mutex> lock(fake.m);
  ASSERT_EQ(fake.calls.size(), 2u);
  EXPECT_EQ(fake.calls[0].stride, 8);
  EXPECT_EQ(fake.calls[1].stride, 1);
  EXPECT_EQ(fake.calls[1].height(96), 96);
}

TEST(RenderLoop, ItsRendersRunAtTheLoweredPriorityAndTheCallersThreadKeepsItsOwn) {
  // render_nice: the loop's thread (which makes the renderer and its pool) runs at nice +N, so
  // the viewer's UI thread gets a core at once for its edits; the caller stays where it was.
  const int base = this_thread_nice();
  if (base > 19 - 5) GTEST_SKIP() << "already at nice " << base;
  BlockingFake fake;
  std::atomic<int> render_nice{-100};
  {
    RenderLoop loop({},
                    [&](const Scene& s, const Camera& c, const RenderOptions& o, Frame& f, const CancelToken* t) {
                      render_nice = this_thread_nice();
                      return fake.render(s, c, o, f, t);
                    },
                    5);
    loop.set_view(view_of(spheres_scene(), 64, 48, 0));
    ASSERT_TRUE(loop.wait_final(20));
  }
  EXPECT_EQ(render_nice.load(), base + 5);
  EXPECT_EQ(this_thread_nice(), base);
  {  // 0: the caller's priority
    RenderLoop loop({},
                    [&](const Scene& s, const Camera& c, const RenderOptions& o, Frame& f, const CancelToken* t) {
                      render_nice = this_thread_nice();
                      return fake.render(s, c, o, f, t);
                    });
    loop.set_view(view_of(spheres_scene(), 64, 48, 0));
    ASSERT_TRUE(loop.wait_final(20));
  }
  EXPECT_EQ(render_nice.load(), base);
}

TEST(RenderLoop, TheRedundantLayoutBuildsAsideAndTheImagesStayTheSame) {
  // A fresh volume whose redundant layout is not built: the loop builds it on its own thread and
  // renders the plain layout meanwhile; the final images equal full renders with the redundant
  // layout (the layouts hold the same samples), before and after the build.
  const BuiltScene b = build_scene(std::make_shared<PreparedVolume>(test::spheres()->volume()),
                                   default_tf(test::spheres()->volume()), SceneParams{});
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); });
  rec.loop = &loop;
  for (double az : {0.0, 50.0}) {
    ViewState v = view_of(b, 100, 80, az);
    v.options.layout = Layout::redundant;
    loop.set_view(v);
    ASSERT_TRUE(loop.wait_final(60));
    const Frame ref = reference_of(v);
    EXPECT_EQ(exact_pixels(*loop.latest().frame, ref), size_t(100 * 80)) << az;
  }
}

TEST(RenderLoop, TheRedundantLayoutIsBuiltAfterTheFirstFinalImage) {
  // Built beside the first view, the layout took both cores from it. Every render of the first
  // view sees the plain layout with the build not started (deferred), the build starts once the
  // final image is out (with no further input), and the next view renders the redundant layout.
  const BuiltScene b = build_scene(std::make_shared<PreparedVolume>(test::spheres()->volume()),
                                   default_tf(test::spheres()->volume()), SceneParams{});
  BlockingFake fake;
  std::mutex m;
  std::vector<std::pair<Layout, LayoutState>> seen;
  std::atomic<RenderLoop*> lp{nullptr};
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); },
                  [&](const Scene& s, const Camera& c, const RenderOptions& o, Frame& f, const CancelToken* t) {
                    {
                      std::lock_guard<std::mutex> lock(m);
                      seen.push_back({o.layout, lp.load()->layout_state()});
                    }
                    return fake.render(s, c, o, f, t);
                  });
  lp = &loop;
  rec.loop = &loop;
  EXPECT_EQ(loop.layout_state(), LayoutState::ready) << "nothing asked for it yet";
  ViewState v = view_of(b, 120, 96, 0);
  v.options.layout = Layout::redundant;
  loop.set_view(v);
  ASSERT_TRUE(loop.wait_final(20));
  {
    std::lock_guard<std::mutex> lock(m);
    ASSERT_EQ(seen.size(), 2u) << "the first view: a grid, then the whole image";
    for (const auto& [layout, state] : seen) {
      EXPECT_EQ(layout, Layout::plain);
      EXPECT_EQ(state, LayoutState::deferred);
    }
    seen.clear();
  }
  for (int i = 0; i < 20000 && loop.layout_state() != LayoutState::ready; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(loop.layout_state(), LayoutState::ready) << "the build starts after the final image by itself";
  ViewState v2 = view_of(b, 120, 96, 40);
  v2.options.layout = Layout::redundant;
  loop.set_view(v2);
  ASSERT_TRUE(loop.wait_final(20));
  std::lock_guard<std::mutex> lock(m);
  ASSERT_FALSE(seen.empty());
  for (const auto& [layout, state] : seen) {
    EXPECT_EQ(layout, Layout::redundant);
    EXPECT_EQ(state, LayoutState::ready);
  }
}

TEST(RefinementPlan, OneWholeRenderWhenItFitsTheChunkTime) {
  // 45 ms for 875x756: over a chunk (35 ms, which leaves time to compose), within the 50 ms
  // that one whole render (nothing to compose) may take.
  CostModel m;
  const double per_px = 45.0 / (875.0 * 756);
  m.add(1000, 1000 * per_px), m.add(4000, 4000 * per_px);
  const std::vector<LatticeChunk> whole = plan_refinement(875, 756, m, m, 35, 50);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(whole[0].stride, 1);
  EXPECT_EQ(whole[0].height(756), 756);
  EXPECT_GT(plan_refinement(875, 756, m, m, 35).size(), 2u) << "without the allowance: a grid and bands";
}

TEST(RefineImage, InterpolatesFromTheFinestCompleteGridAndEndsExact) {
  const int w = 13, h = 9;
  Frame full;
  full.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 4; ++k) full.rgba[(size_t(y) * w + x) * 4 + k] = float(x + 100 * y + k) / 1024.0f;
  RefineImage img;
  img.reset(w, h, std::make_shared<Frame>());
  size_t last_exact = 0;
  for (const LatticeChunk& c : plan_refinement(w, h, CostModel(), CostModel(), 35)) {
    Frame compact;
    compact.resize(c.width(w), c.height(h));
    for (int j = 0; j < compact.height; ++j)
      for (int i = 0; i < compact.width; ++i)
        std::memcpy(&compact.rgba[(size_t(j) * compact.width + i) * 4], full.pixel(c.x + c.stride * i, c.y + c.stride * (c.row0 + j)),
                    16);
    img.add(c, compact);
    EXPECT_GT(img.exact_pixels(), last_exact);
    last_exact = img.exact_pixels();
    ASSERT_GT(img.complete_stride(), 0);
    Frame shown;
    img.compose(shown);
    // The test image is linear in x and y: bilinear interpolation away from the right and bottom
    // edges (where the last grid point repeats) reproduces it.
    const int g = img.complete_stride();
    const int gx = ((w - 1) / g) * g, gy = ((h - 1) / g) * g;
    for (int y = 0; y <= gy; ++y)
      for (int x = 0; x <= gx; ++x) EXPECT_NEAR(shown.pixel(x, y)[1], full.pixel(x, y)[1], 1e-5f) << x << "," << y;
  }
  EXPECT_TRUE(img.complete());
  EXPECT_EQ(std::memcmp(img.pixels().rgba.data(), full.rgba.data(), full.rgba.size() * 4), 0);
}

TEST(RefineImage, ComposingAndConvertingOverAPoolGiveTheSameBits) {
  // Odd sizes (a last piece of rows shorter than the others), a partly cast image at every grid
  // stride, and values outside [0, 1] and NaN for the 8-bit copy.
  const int w = 71, h = 53;
  Frame full;
  full.resize(w, h);
  for (size_t i = 0; i < full.rgba.size(); ++i) full.rgba[i] = float((i * 2654435761u) % 1000) / 900.0f - 0.05f;
  full.rgba[17] = NAN;
  ThreadPool pool(1);
  for (const int stride : {8, 4, 2, 1}) {
    RefineImage img;
    img.reset(w, h, std::make_shared<Frame>());
    // Every pixel of the grid, plus one band at full resolution.
    for (const LatticeChunk c : {LatticeChunk{stride, 0, 0}, LatticeChunk{1, 0, 0, 16, 16}}) {
      Frame compact;
      compact.resize(c.width(w), c.height(h));
      for (int j = 0; j < compact.height; ++j)
        for (int i = 0; i < compact.width; ++i)
          std::memcpy(&compact.rgba[(size_t(j) * compact.width + i) * 4],
                      full.pixel(c.x + c.stride * i, c.y + c.stride * (c.row0 + j)), 16);
      img.add(c, compact);
    }
    ASSERT_EQ(img.complete_stride(), stride);
    Frame one, split, live, dropped;
    img.compose(one);
    img.compose(split, &pool);
    ASSERT_EQ(one.rgba.size(), split.rgba.size());
    EXPECT_EQ(std::memcmp(one.rgba.data(), split.rgba.data(), one.rgba.size() * sizeof(float)), 0) << stride;
    // A token not cancelled changes nothing; a cancelled one skips every piece of rows (the
    // frame keeps what it held: the caller drops it).
    std::atomic<uint64_t> gen{5};
    const CancelToken token{&gen, 5};
    img.compose(live, &pool, &token);
    EXPECT_EQ(std::memcmp(one.rgba.data(), live.rgba.data(), one.rgba.size() * sizeof(float)), 0) << stride;
    dropped.resize(w, h);
    std::fill(dropped.rgba.begin(), dropped.rgba.end(), -7.0f);
    gen = 6;
    img.compose(dropped, &pool, &token);
    EXPECT_TRUE(std::all_of(dropped.rgba.begin(), dropped.rgba.end(), [](float v) { return v == -7.0f; })) << stride;
  }
  Frame8 a, b;
  to_rgba8(full, a);
  to_rgba8(full, b, &pool);
  EXPECT_TRUE(a.rgba == b.rgba);
  EXPECT_EQ(b.rgba[17], 0);                        // NaN
  EXPECT_EQ(b.width, w);
  EXPECT_EQ(b.height, h);
}

TEST(RenderLoop, RefinementEndsBitIdenticalToAFullRenderAndNeverGetsWorse) {
  const BuiltScene b = spheres_scene();
  for (Isa isa : {Isa::scalar, Isa::automatic}) {
    Recorder rec;
    RenderLoop loop([&] { rec.on_publish(); });
    rec.loop = &loop;
    ViewState v = view_of(b, 150, 122, 30);
    v.options.isa = isa;
    v.tag = 5;
    loop.set_view(v);
    ASSERT_TRUE(loop.wait_final(60));
    const Frame ref = reference_of(v);
    const std::vector<DisplayFrame> frames = rec.take();
    ASSERT_FALSE(frames.empty());
    size_t last_exact = 0;
    double last_fraction = 0;
    for (const DisplayFrame& f : frames) {
      ASSERT_TRUE(f.error.empty()) << f.error;
      ASSERT_NE(f.pass, Pass::interactive);
      EXPECT_EQ(f.tag, 5u);
      // The display's 8-bit copy is of this very image.
      ASSERT_TRUE(f.frame8);
      Frame8 want;
      to_rgba8(*f.frame, want);
      EXPECT_EQ(f.frame8->width, f.frame->width);
      EXPECT_TRUE(f.frame8->rgba == want.rgba);
      const size_t exact = exact_pixels(*f.frame, ref);
      EXPECT_GE(exact, last_exact) << "a refinement image lost exact pixels";
      EXPECT_GE(f.exact_fraction, last_fraction);
      last_exact = exact, last_fraction = f.exact_fraction;
    }
    EXPECT_EQ(frames.back().pass, Pass::final);
    EXPECT_GE(frames.size(), 2u) << "a coarse image before the final one";
    EXPECT_LT(frames.front().exact_fraction, 0.1) << "the first image is the stride-4 grid";
    EXPECT_EQ(exact_pixels(*frames.back().frame, ref), size_t(ref.width) * ref.height) << isa_name(isa);
    EXPECT_EQ(loop.latest().frame->width, 150);
    EXPECT_FALSE(loop.busy());
  }
}

TEST(RenderLoop, InteractionGivesGovernedFramesThenAFinalImageOfTheLastView) {
  const BuiltScene b = spheres_scene();
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); });
  rec.loop = &loop;
  loop.set_view(view_of(b, 160, 120, 0));
  ASSERT_TRUE(loop.wait_final(60));
  rec.take();
  ViewState v;
  for (int i = 0; i <= 12; ++i) {
    v = view_of(b, 160, 120, 3.0 * i);
    v.tag = uint64_t(100 + i);
    const double t = loop.now_ms();
    loop.interact(i == 0 ? InputPhase::start : InputPhase::move, v, t);
    std::this_thread::sleep_for(std::chrono::milliseconds(8));
  }
  loop.interact(InputPhase::end, v);
  ASSERT_TRUE(loop.wait_final(60));
  const std::vector<DisplayFrame> frames = rec.take();
  int interactive = 0;
  for (const DisplayFrame& f : frames) {
    if (f.pass != Pass::interactive) continue;
    ++interactive;
    EXPECT_GE(f.input_t_ms, 0);
    EXPECT_LE(f.input_t_ms, f.publish_t_ms);
    EXPECT_GE(f.tag, 100u);
    EXPECT_GT(f.scale, 0);
    EXPECT_LE(f.scale, 1);
    int w, h;
    FrameGovernor::scaled_size(160, 120, f.scale, w, h);
    EXPECT_EQ(f.frame->width, w);
    EXPECT_EQ(f.frame->height, h);
  }
  EXPECT_GE(interactive, 1);
  ASSERT_EQ(frames.back().pass, Pass::final);
  EXPECT_EQ(frames.back().tag, 112u);
  const Frame ref = reference_of(v);
  EXPECT_EQ(exact_pixels(*frames.back().frame, ref), size_t(ref.width) * ref.height);
}

TEST(RenderLoop, InputCancelsRefinementAndGoesBackToGovernedFrames) {
  // The ground-truth method is slow enough that a refinement is surely in flight.
  const BuiltScene b = spheres_scene(Method::reference);
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); });
  rec.loop = &loop;
  // (A tile of it must stay short enough under TSan on a loaded machine: the cancel waits for
  // the tiles in flight.)
  ViewState slow = view_of(b, 120, 96, 10, Method::reference);
  slow.options.reference_step = 1.0 / 16;
  slow.tag = 1;
  loop.set_view(slow);
  // Wait for the first refinement image, then move.
  for (int i = 0; i < 6000 && loop.latest().serial == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_GT(loop.latest().serial, 0u);
  ASSERT_NE(loop.latest().pass, Pass::final) << "the refinement finished before the input came";
  ViewState moved = view_of(b, 120, 96, 40);  // preint: the governed frames are quick
  moved.scene = spheres_scene().scene;
  moved.tag = 2;
  loop.interact(InputPhase::start, moved);
  for (int i = 0; i < 120000 && loop.latest().tag != 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(loop.latest().tag, 2u);
  EXPECT_EQ(loop.latest().pass, Pass::interactive);
  EXPECT_GE(loop.cancelled_count(), 1u);
  EXPECT_GE(loop.latest().cancelled, 1u);
  loop.interact(InputPhase::end, moved);
  ASSERT_TRUE(loop.wait_final(60));
  for (const DisplayFrame& f : rec.take()) EXPECT_FALSE(f.tag == 1 && f.pass == Pass::final);
}

TEST(RenderLoop, GovernorOffRendersFullQualityAndTheLastFrameIsFinal) {
  const BuiltScene b = spheres_scene();
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); });
  rec.loop = &loop;
  GovernorSettings off;
  off.enabled = false;
  loop.set_governor(off);
  ViewState v = view_of(b, 90, 70, 20);
  loop.interact(InputPhase::start, v);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  loop.interact(InputPhase::end, v);
  ASSERT_TRUE(loop.wait_final(60));
  const std::vector<DisplayFrame> frames = rec.take();
  ASSERT_GE(frames.size(), 2u);
  for (const DisplayFrame& f : frames) {
    EXPECT_EQ(f.scale, 1);
    EXPECT_NE(f.pass, Pass::refine);
  }
  EXPECT_EQ(frames.back().pass, Pass::final);
  EXPECT_EQ(frames.back().frame, frames[frames.size() - 2].frame) << "the full-quality frame itself";
  EXPECT_EQ(exact_pixels(*frames.back().frame, reference_of(v)), size_t(90 * 70));
}

TEST(RenderLoop, ALightingChangeAtTheReleaseIsRenderedNotTheFrameOnScreen) {
  // A lighting slider changes the options, not the scene: the full-quality governed frame on
  // screen (unlit) is not the final image of the released view (lit), which must be rendered.
  SceneParams p;
  p.method = Method::preint;
  p.threshold = 20.0;
  p.shade = true;  // the tables carry the lit ones; unlit views of it render too
  const BuiltScene b = build_scene(test::spheres(), default_tf(test::spheres()->volume()), p);
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); });
  rec.loop = &loop;
  GovernorSettings off;
  off.enabled = false;
  loop.set_governor(off);
  const ViewState unlit = view_of(b, 90, 70, 20);
  ViewState lit = unlit;
  lit.options.shading.on = true;
  loop.interact(InputPhase::start, unlit);
  for (int i = 0; i < 20000 && !loop.latest().frame; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(loop.latest().frame);
  loop.interact(InputPhase::end, lit);
  ASSERT_TRUE(loop.wait_final(60));
  const Frame want = reference_of(lit);
  ASSERT_NE(want.rgba, reference_of(unlit).rgba);
  EXPECT_EQ(exact_pixels(*loop.latest().frame, want), size_t(90 * 70));
}

TEST(RenderLoop, ErrorsArePublishedAndShutdownMidRefinementIsClean) {
  const BuiltScene b = spheres_scene();
  {
    RenderLoop loop;
    ViewState v = view_of(b, 64, 64, 0);
    v.options.ert = 2;  // rejected by the renderer
    loop.set_view(v);
    ASSERT_TRUE(loop.wait_final(60));
    EXPECT_FALSE(loop.latest().error.empty());
  }
  {
    RenderLoop loop;
    ViewState v = view_of(spheres_scene(Method::reference), 300, 300, 0, Method::reference);
    loop.set_view(v);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }  // destroyed while refining: cancels at the next tile and joins
}

TEST(FramePool, ReusesAFrameOnceItsLastReaderDropsIt) {
  FramePool pool;
  std::shared_ptr<Frame> a = pool.acquire(32, 16);
  const Frame* first = a.get();
  std::shared_ptr<const Frame> reader = a;  // published: the UI holds it
  a.reset();
  std::shared_ptr<Frame> b = pool.acquire(32, 16);
  EXPECT_NE(b.get(), first) << "a frame still read must not be rendered into";
  reader.reset();
  EXPECT_EQ(pool.free_count(), 1u);
  std::shared_ptr<Frame> c = pool.acquire(30, 16);
  EXPECT_EQ(c.get(), first);
  EXPECT_EQ(c->width, 30);
  EXPECT_EQ(c->rgba.size(), size_t(30 * 16 * 4));
  // A frame released on another thread comes back too.
  std::thread([f = std::move(c)]() mutable { f.reset(); }).join();
  EXPECT_EQ(pool.free_count(), 1u);
}

TEST(RenderLoop, AReleaseCancelsTheGovernedFrameInFlightAndAMoveDoesNot) {
  BlockingFake fake;
  fake.block = true;
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); },
                  [&](const Scene& s, const Camera& c, const RenderOptions& o, Frame& f, const CancelToken* t) {
                    return fake.render(s, c, o, f, t);
                  });
  rec.loop = &loop;
  const BuiltScene b = spheres_scene();
  ViewState a = view_of(b, 120, 96, 0);
  a.tag = 1;
  // No cost model yet: the governed frame is at half scale, so a release may cancel it.
  loop.interact(InputPhase::start, a);
  ASSERT_TRUE(fake.wait_blocked(true)) << "no governed frame went in flight";
  ViewState moved = view_of(b, 120, 96, 10);
  moved.tag = 2;
  loop.interact(InputPhase::move, moved);
  EXPECT_FALSE(fake.blocked_and_cancelled()) << "a move cancelled the governed frame in flight";
  EXPECT_TRUE(fake.wait_blocked(true));
  // The cancel's latency runs from the release that cancels the frame, not from the move before
  // it (the interaction bench once reported a frame's length, ~17 ms, as a cancel: issue 10 (c)).
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  loop.interact(InputPhase::end, moved);
  ASSERT_TRUE(fake.wait_blocked(false));
  EXPECT_TRUE(fake.saw_cancel) << "the release did not cancel the governed frame in flight";
  ASSERT_TRUE(loop.wait_final(20));
  EXPECT_EQ(loop.cancelled_count(), 1u);
  const std::vector<DisplayFrame> frames = rec.take();
  ASSERT_FALSE(frames.empty());
  for (const DisplayFrame& f : frames) EXPECT_NE(f.pass, Pass::interactive) << "the cancelled frame was shown";
  EXPECT_EQ(frames.front().cancelled, 1u);
  EXPECT_GE(frames.front().cancel_ms, 0);
  EXPECT_LT(frames.front().cancel_ms, 100);
  EXPECT_EQ(frames.back().pass, Pass::final);
  EXPECT_EQ(frames.back().tag, 2u);
  EXPECT_EQ(frames.back().frame->width, 120);
  EXPECT_EQ(frames.back().frame->rgba[2], 0.75f);
}

namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every table of two bakes, to the bit.
void expect_same_tables(const BakedTables& a, const BakedTables& b, const char* what) {
  EXPECT_EQ(a.step, b.step) << what;
  EXPECT_TRUE(same_bits(a.summed, b.summed)) << what;
  EXPECT_TRUE(same_bits(a.point, b.point)) << what;
  EXPECT_TRUE(same_bits(a.color_tau, b.color_tau)) << what;
  EXPECT_TRUE(same_bits(a.full, b.full)) << what;
  EXPECT_TRUE(same_bits(a.full_back, b.full_back)) << what;
  EXPECT_TRUE(same_bits(a.full_lit, b.full_lit)) << what;
  EXPECT_TRUE(same_bits(a.moment, b.moment)) << what;
  EXPECT_TRUE(same_bits(a.cell_prefix, b.cell_prefix)) << what;
}

ViewState view_at(const BuiltScene& b, int w, int h, double azimuth, Method m) {
  ViewState v = view_of(b, w, h, azimuth, m);
  v.scene_factor = b.step_factor, v.base_step = b.base_step;
  return v;
}

}  // namespace

TEST(SceneAtFactor, AnEditBakedAtTheGovernedStepGivesTheViewsOwnTablesToTheBit) {
  // Lit preint-full: every table a TF edit bakes (the 2D table and its lit companion too).
  SceneParams p;
  p.method = Method::preint_full;
  p.threshold = 20.0;
  p.step = 0.7;
  p.shade = true;
  const auto vol = test::spheres();
  const TransferFunction tf = default_tf(vol->volume());
  const BuiltScene own = build_scene(vol, tf, p);
  const BuiltScene coarse = build_scene(vol, tf, p, 1.75);
  EXPECT_EQ(coarse.step_factor, 1.75);
  EXPECT_EQ(coarse.base_step, 0.7);
  EXPECT_EQ(coarse.scene->tables->step, float(0.7 * 1.75));
  const ViewState vo = view_at(own, 64, 48, 10, p.method), vc = view_at(coarse, 64, 48, 10, p.method);
  // The governed frames at the edit's factor render its scene as it is: no bake.
  EXPECT_EQ(scene_at_factor(vc, 1.75), coarse.scene);
  EXPECT_EQ(scene_at_factor(vo, 1), own.scene);
  // The final image's scene: the view's own step, the same tables as an edit baked there, and
  // the edit's ESS map (the same map as the own step's).
  const auto back = scene_at_factor(vc, 1);
  expect_same_tables(*back->tables, *own.scene->tables, "factor 1.75 -> 1");
  EXPECT_EQ(back->ess, coarse.scene->ess);
  EXPECT_TRUE(back->ess->empty == own.scene->ess->empty);
  EXPECT_EQ(back->bake.step, 0.7);
  // Another factor from either: as the loop re-bakes at a new governed step.
  expect_same_tables(*scene_at_factor(vc, 2.5)->tables, *build_scene(vol, tf, p, 2.5).scene->tables, "1.75 -> 2.5");
  expect_same_tables(*scene_at_factor(vo, 1.75)->tables, *coarse.scene->tables, "1 -> 1.75");
}

TEST(RenderLoop, AViewBakedAtALargerStepEndsOnTheFullRenderOfItsOwnStep) {
  SceneParams p;
  p.method = Method::preint;
  p.threshold = 20.0;
  const auto vol = test::spheres();
  const TransferFunction tf = default_tf(vol->volume());
  const BuiltScene own = build_scene(vol, tf, p), coarse = build_scene(vol, tf, p, 2);
  Recorder rec;
  RenderLoop loop([&] { rec.on_publish(); });
  rec.loop = &loop;
  EXPECT_EQ(loop.step_factor_hint(), 1);
  ViewState v;
  for (int i = 0; i <= 6; ++i) {
    v = view_at(coarse, 120, 90, 4.0 * i, p.method);
    loop.interact(i == 0 ? InputPhase::start : InputPhase::move, v, loop.now_ms());
    std::this_thread::sleep_for(std::chrono::milliseconds(8));
  }
  loop.interact(InputPhase::end, v);
  ASSERT_TRUE(loop.wait_final(60));
  const std::vector<DisplayFrame> frames = rec.take();
  ASSERT_FALSE(frames.empty());
  ASSERT_EQ(frames.back().pass, Pass::final);
  EXPECT_EQ(frames.back().step, own.scene->tables->step);
  EXPECT_EQ(loop.step_factor_hint(), 1) << "no interaction runs";
  const Frame ref = reference_of(view_of(own, 120, 90, 24, p.method));
  EXPECT_EQ(exact_pixels(*frames.back().frame, ref), size_t(ref.width) * ref.height);
}
