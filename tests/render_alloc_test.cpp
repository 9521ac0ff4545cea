// Renderer::render() allocates nothing once a Renderer has rendered a frame of that size: the
// pool, the per-thread slots, the ESS coverage and the frame are reused (issue 5: no allocation
// per frame). Its own executable, since it replaces the global operator new to count.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "render.h"
#include "volume.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Not inlined: GCC would otherwise see free() meet a new-expression and warn
// (-Wmismatched-new-delete), though the pair is consistent.
__attribute__((noinline)) void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace tauview {
namespace {

TEST(RenderAllocations, NoneOnceTheRendererHasRenderedAFrameOfThatSize) {
  auto pv = std::make_shared<PreparedVolume>(make_builtin("marschner-lobb"));
  const char* tf = R"({"unit_distance": 1.0, "opacity": [[0, 0.0], [40, 0.0], [90, 0.6], [255, 0.9]],
    "color": [[0, 1.0, 0.0, 0.0], [255, 0.1, 0.2, 1.0]]})";
  Scene scene = make_scene(pv, parse_tf(tf, "tf"), Method::preint, 0.7, 30.0);
  Renderer r(2);
  Frame f;
  OrbitParams o;
  o.azimuth_deg = 30, o.elevation_deg = 20;
  for (Isa isa : {Isa::automatic, Isa::scalar})
    for (bool nominal : {true, false}) {
      RenderOptions opts;
      opts.width = 97, opts.height = 61;
      opts.isa = isa;
      opts.nominal = nominal;
      opts.layout = Layout::redundant;
      const Camera first = orbit_camera(o, pv->volume().bounding_radius());
      r.render(scene, first, opts, f);  // sizes the frame, slots and coverage
      for (int view = 1; view <= 3; ++view) {
        OrbitParams ov = o;
        ov.azimuth_deg += 40 * view;
        const Camera cam = orbit_camera(ov, pv->volume().bounding_radius());
        const long before = g_allocations.load();
        const RenderStats st = r.render(scene, cam, opts, f);
        EXPECT_EQ(g_allocations.load() - before, 0) << isa_name(isa) << " nominal " << nominal << " view " << view;
        EXPECT_GT(st.samples, 0u);
      }
    }
}

}  // namespace
}  // namespace tauview
