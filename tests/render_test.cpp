// Known answers of the raycaster: constant slabs, a linear ramp through a thin TF spike,
// invariances (threshold, ESS, threads, layout), camera orientation, and the reference's
// convergence.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>

#include "error.h"
#include "kernel.h"
#include "test_util.h"

namespace tauview {
namespace {

using test::compare;
using test::identical;
using test::kTableMethods;
using test::ortho_z;
using test::prepare;

RenderOptions opts(Method m, int w = 32, int h = 32) { return test::scalar_options(m, w, h); }

// [SECTION] Constant slab: alpha = 1 - exp(-tau L)

TEST(ConstantSlab, OpacityIsOneMinusExpOfTauL) {
  // 17 x 17 x 17 voxels at spacing 1: central rays along z cross L = 16 (a whole number of
  // steps for d = 0.5 and a partial last step for d = 0.9, 0.45 and 0.7).
  Volume v = make_constant({17, 17, 17}, 100);
  auto pv = prepare(v);
  const double a = 0.15, tau = -std::log(1 - a), L = 16;
  const double want = 1 - std::exp(-tau * L);
  for (double d : {0.5, 0.9, 0.45, 0.7}) {
    for (Method m : kAllMethods) {
      Scene s = make_scene(pv, test::constant_tf(a), m, d, std::nullopt);
      RenderOptions o = opts(m, 9, 9);
      o.reference_step = 1.0 / 8;
      Frame f = test::render(s, ortho_z(v.bounding_radius()), o);
      float got = f.pixel(4, 4)[3];
      double x = tau * d;
      if (m == Method::preint) {
        // Per segment the four lines err by at most 0.0026 (x < 1): the slab's error is bounded
        // by the sum of per-segment errors times the translucency.
        EXPECT_NEAR(got, want, 0.0026 * L / d) << "d " << d;
        EXPECT_NEAR(got, want, 0.01) << "d " << d;
      } else if (m == Method::preint_simple) {
        // Documented bias: alpha per segment is x itself, so the slab gives 1 - (1 - x)^(L/d).
        double biased = 1 - std::pow(1 - x, std::floor(L / d)) * (1 - x * (L / d - std::floor(L / d)));
        EXPECT_NEAR(got, biased, 1e-4) << "d " << d;
        EXPECT_GE(got, want - 1e-6);
      } else {
        EXPECT_NEAR(got, want, 2e-5) << method_name(m) << " d " << d;
      }
    }
  }
}

TEST(ConstantSlab, PathLengthFollowsSpacingAndDirection) {
  // Anisotropic spacing: the box is 16 x 16 x 32 world units; a ray along z crosses 32.
  Volume v = make_constant({17, 17, 17}, 100);
  v.spacing = {1, 1, 2};
  auto pv = prepare(v);
  const double tau = -std::log(1 - 0.05);
  Scene s = make_scene(pv, test::constant_tf(0.05), Method::preint_exact, 0.9, std::nullopt);
  Frame f = test::render(s, ortho_z(v.bounding_radius()), opts(Method::preint_exact, 9, 9));
  EXPECT_NEAR(f.pixel(4, 4)[3], 1 - std::exp(-tau * 32), 2e-5);
  // Diagonal view: the central ray crosses the box corner to corner.
  Volume c = make_constant({17, 17, 17}, 100);
  auto pc = prepare(c);
  Scene sc = make_scene(pc, test::constant_tf(0.05), Method::preint_exact, 0.9, std::nullopt);
  OrbitParams p;
  p.ortho = true;
  p.azimuth_deg = 45;
  p.elevation_deg = std::atan(1 / std::sqrt(2.0)) * 180 / 3.14159265358979323846;
  Frame g = test::render(sc, orbit_camera(p, c.bounding_radius()), opts(Method::preint_exact, 9, 9));
  EXPECT_NEAR(g.pixel(4, 4)[3], 1 - std::exp(-tau * 16 * std::sqrt(3.0)), 1e-3);
}

TEST(ConstantSlab, StandardColourIsColourTimesAlpha) {
  Volume v = make_constant({17, 17, 17}, 100);
  auto pv = prepare(v);
  Scene s = make_scene(pv, test::constant_tf(0.2, 0.8, 0.4, 0.2), Method::standard, 0.5, std::nullopt);
  Frame f = test::render(s, ortho_z(v.bounding_radius()), opts(Method::standard, 9, 9));
  const float* p = f.pixel(4, 4);
  EXPECT_NEAR(p[0], 0.8 * p[3], 1e-5);
  EXPECT_NEAR(p[1], 0.4 * p[3], 1e-5);
  EXPECT_NEAR(p[2], 0.2 * p[3], 1e-5);
}

// [SECTION] Linear ramp through a thin spike: the paper's point

TEST(LinearRamp, PreIntegrationCatchesAThinSpikeThatPointSamplingMisses) {
  // s = v0 + 4 x along x (exactly linear), a TF spike of half-width 2 at s = 100: 0.5 voxel
  // wide in space, narrower than the step d = 0.9. The exact opacity is known in closed form:
  // the integral of tau along the ray is (area of the spike in s) / (ds/dx) = 2 tau_p / 4.
  TransferFunction tf;
  tf.opacity = {{0, 0}, {98, 0}, {100, 0.9}, {102, 0}, {255, 0}};
  tf.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  const double tau_p = -std::log(0.1);
  const double want = 1 - std::exp(-2 * tau_p / 4);
  OrbitParams cam;
  cam.ortho = true;
  cam.azimuth_deg = 90;  // on +x, looking down -x along the ramp
  double err[6] = {}, simple_signed = 0;
  int n = 0;
  for (double v0 : {0.0, 0.4, 0.8, 1.2, 1.6, 2.0, 2.4, 2.8}) {
    Volume v;
    v.dims = {64, 8, 8};
    v.is16 = true;  // 16-bit so v0 + 4x stays exact
    v.data16.resize(v.voxel_count());
    v.value_scale = 1.0 / 16;
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 64; ++x) v.data16[v.index(x, y, z)] = uint16_t(std::lround((v0 + 4.0 * x) * 16));
    auto pv = prepare(v);
    int mi = 0;
    for (Method m : kTableMethods) {
      // Window [0, 255] in data units keeps 256 table entries = one per data value.
      Scene s = make_scene(pv, tf, m, 0.9, std::nullopt, DataWindow{0, 255});
      // One pixel: its ray runs through the centre of the box, along x.
      Frame f = test::render(s, orbit_camera(cam, v.bounding_radius()), opts(m, 1, 1));
      if (m == Method::preint_simple) simple_signed += f.pixel(0, 0)[3] - want;
      err[mi++] += std::abs(f.pixel(0, 0)[3] - want);
    }
    ++n;
  }
  for (double& e : err) e /= n;
  std::printf("mean opacity error at d = 0.9 (exact %.4f): standard %.4f, preint %.4f, preint-simple %.4f, "
              "preint-exact %.4f, preint-full %.4f\n", want, err[0], err[1], err[2], err[3], err[4]);
  EXPECT_GT(err[0], 0.1);               // point sampling misses or overshoots the spike
  EXPECT_LT(err[1], 0.1 * err[0]);      // preint: a small fraction of standard's error
  EXPECT_LT(err[3], 0.02 * err[0]);     // preint-exact: essentially exact
  EXPECT_LT(err[4], 0.05 * err[0]);     // preint-full
  // preint-simple's alpha = x saturates to 1 on a spike this dense: it overestimates (its
  // documented bias), by about the same amount on every phase.
  EXPECT_NEAR(simple_signed / n, err[2], 1e-6);
  EXPECT_GT(simple_signed, 0);
}

// [SECTION] Invariances

struct SceneCase {
  const char* name;
  std::string volume;
  std::optional<double> threshold;
};

Scene scene_for(const std::string& name, Method m, double d, std::optional<double> threshold) {
  static std::map<std::string, std::shared_ptr<const PreparedVolume>> cache;
  auto& pv = cache[name];
  if (!pv) pv = prepare(make_builtin(name));
  TransferFunction tf = default_tf(pv->volume());
  return make_scene(pv, tf, m, d, threshold);
}

Camera oblique(double radius) {
  OrbitParams p;
  p.azimuth_deg = 33, p.elevation_deg = 21;
  return orbit_camera(p, radius);
}

TEST(Threshold, SkippingBySmaxGivesExactlyTheImageOfTheZeroedTf) {
  for (Method m : kTableMethods) {
    Scene s = scene_for("nested-spheres", m, 0.7, 90.0);
    RenderOptions o = opts(m, 40, 40);
    o.ert = 0.004f;
    Camera cam = oblique(s.volume->volume().bounding_radius());
    Frame skip = test::render(s, cam, o);
    o.threshold_skip = false;
    Frame full = test::render(s, cam, o);
    EXPECT_TRUE(identical(skip, full)) << method_name(m) << " max diff " << compare(skip, full).max;
  }
}

TEST(Threshold, ChangesNothingWhenTheTfIsAlreadyZeroBelowIt) {
  std::string path;
  if (!test::shared_file("tf/table1.json", path)) GTEST_SKIP() << path << " is absent";
  TransferFunction tf = load_tf(path);  // zero below 52
  auto pv = prepare(make_builtin("marschner-lobb"));
  for (Method m : kTableMethods) {
    Scene with = make_scene(pv, tf, m, 0.9, 32.0);
    Scene without = make_scene(pv, tf, m, 0.9, std::nullopt);
    Camera cam = oblique(pv->volume().bounding_radius());
    RenderOptions o = opts(m, 40, 40);
    EXPECT_TRUE(identical(test::render(with, cam, o), test::render(without, cam, o))) << method_name(m);
  }
}

TEST(EmptySpaceSkipping, OnAndOffGiveIdenticalImages) {
  size_t empty_cells = 0;
  for (const char* vol : {"nested-spheres", "marschner-lobb"})
    for (Method m : kTableMethods)
      for (std::optional<double> thr : {std::optional<double>(), std::optional<double>(120.0)}) {
        Scene s = scene_for(vol, m, 0.45, thr);
        empty_cells += s.ess->empty_count;
        RenderOptions o = opts(m, 48, 40);
        o.ert = 0.004f;
        Camera cam = oblique(s.volume->volume().bounding_radius());
        Frame on = test::render(s, cam, o);
        o.ess = false;
        Frame off = test::render(s, cam, o);
        EXPECT_TRUE(identical(on, off)) << vol << " " << method_name(m) << " max diff " << compare(on, off).max;
      }
  EXPECT_GT(empty_cells, 1000u) << "the test needs empty macrocells to skip";
}

// bake_scene is the one bake + classify (make_scene, the viewer's scene builder and the render
// loop's coarse copy): its tables follow the method and shading, it records what it baked, and a
// copy at a longer step that reuses the ESS map renders exactly what a fresh bake at that step does.
TEST(BakeScene, TablesFollowTheMethodAndACoarseCopyReusingTheEssMapIsExact) {
  const auto pv = test::spheres();
  const DataWindow w = default_window(pv->volume());
  for (bool shade : {false, true})
    for (Method m : {Method::preint, Method::preint_full, Method::standard}) {
      const BakeParams p = bake_params(m, 0.5, 120.0, w, 256, shade);
      EXPECT_EQ(p.full_table, m == Method::preint_full);
      EXPECT_EQ(p.moments, shade);
      EXPECT_EQ(p.full_back_table, shade && m == Method::preint_full);
      SceneBuildTimes times;
      const Scene s = bake_scene(pv, default_tf(pv->volume()), p, nullptr, &times);
      EXPECT_EQ(s.tables->full.empty(), m != Method::preint_full);
      EXPECT_EQ(s.tables->moment.empty(), !shade);
      EXPECT_EQ(s.tables->full_back.empty(), !(shade && m == Method::preint_full));
      EXPECT_EQ(s.threshold, std::optional<double>(120.0));
      EXPECT_EQ(s.bake.step, 0.5);
      EXPECT_GT(times.bake_us, 0);
      EXPECT_GT(times.ess_us, 0);

      BakeParams coarse = s.bake;
      coarse.step *= 2.5;
      SceneBuildTimes reuse_times;
      const Scene c = bake_scene(s.volume, s.tf, coarse, s.ess, &reuse_times);
      EXPECT_EQ(c.ess, s.ess);
      EXPECT_EQ(reuse_times.ess_us, 0);
      const Scene fresh = make_scene(pv, default_tf(pv->volume()), m, 1.25, 120.0, w, 256, shade);
      RenderOptions o = opts(m, 40, 36);
      o.shading.on = shade;
      const Camera cam = oblique(pv->volume().bounding_radius());
      const Frame a = test::render(c, cam, o), b = test::render(fresh, cam, o);
      EXPECT_TRUE(identical(a, b)) << method_name(m) << " shade " << shade << " max diff " << compare(a, b).max;
      EXPECT_FALSE(identical(a, test::render(s, cam, o))) << "the step must change the image";
    }
}

TEST(EmptySpaceSkipping, TakesFewerSamples) {
  Scene s = scene_for("nested-spheres", Method::preint, 0.5, 120.0);
  RenderOptions o = opts(Method::preint, 48, 48);
  Camera cam = oblique(s.volume->volume().bounding_radius());
  Frame f;
  Renderer r(1);
  uint64_t on = r.render(s, cam, o, f).samples;
  o.ess = false;
  uint64_t off = r.render(s, cam, o, f).samples;
  EXPECT_LT(on, off * 3 / 4);
}

TEST(Threads, OneAndManyThreadsAreBitIdentical) {
  for (Method m : {Method::preint, Method::standard, Method::preint_full}) {
    Scene s = scene_for("marschner-lobb", m, 0.45, std::nullopt);
    RenderOptions o = opts(m, 61, 47);  // not a multiple of the tile size
    o.ert = 0.004f;
    Camera cam = oblique(s.volume->volume().bounding_radius());
    Frame one = test::render(s, cam, o);
    for (int t : {2, 3, 8}) {
      o.threads = t;
      EXPECT_TRUE(identical(one, test::render(s, cam, o))) << method_name(m) << " threads " << t;
    }
  }
}

TEST(Threads, ARendererIsReusableAcrossFramesAndThreadCounts) {
  Scene s = scene_for("marschner-lobb", Method::preint, 0.9, std::nullopt);
  Camera cam = oblique(s.volume->volume().bounding_radius());
  Renderer r(4);
  RenderOptions o = opts(Method::preint, 33, 33);
  Frame first, again;
  r.render(s, cam, o, first);
  for (int i = 0; i < 20; ++i) {
    o.threads = 1 + i % 4;
    r.render(s, cam, o, again);
    ASSERT_TRUE(identical(first, again)) << i;
  }
}

TEST(Layout, RedundantAndPlainAreBitIdentical) {
  for (Method m : {Method::preint, Method::standard}) {
    Scene s = scene_for("nested-spheres", m, 0.7, std::nullopt);
    RenderOptions o = opts(m, 40, 40);
    Camera cam = oblique(s.volume->volume().bounding_radius());
    Frame plain = test::render(s, cam, o);
    o.layout = Layout::redundant;
    EXPECT_TRUE(identical(plain, test::render(s, cam, o))) << method_name(m);
  }
  Volume v16 = make_ramp_x({20, 12, 9}, 0, 4000, true);
  auto pv = prepare(v16);
  Scene s = make_scene(pv, default_tf(pv->volume()), Method::preint, 0.6, std::nullopt);
  RenderOptions o = opts(Method::preint, 30, 30);
  Camera cam = oblique(v16.bounding_radius());
  Frame plain = test::render(s, cam, o);
  o.layout = Layout::redundant;
  EXPECT_TRUE(identical(plain, test::render(s, cam, o))) << "uint16";
}

// The redundant layout itself: every cell holds its 8 corners in the documented order
// (000, 100, 010, 110, 001, 101, 011, 111), for 8- and 16-bit samples, with odd dimensions so
// that a row or slice stride of the cells (n - 1) is not a multiple of anything convenient;
// the buffer is aligned for the kernels' loads and exactly redundant_bytes() long. The second
// size (over 2^20 voxels) is built by several threads in slabs of cell slices (the TSan pass
// runs this test): a slab boundary off by one would leave or overwrite a cell.
TEST(Layout, RedundantCellsHoldTheirEightCornersInOrder) {
  for (const std::array<int, 3> dims : {std::array<int, 3>{7, 5, 4}, std::array<int, 3>{129, 101, 83}}) {
    for (bool is16 : {false, true}) {
      Volume v = make_constant(dims, 0);
      if (is16) v.is16 = true, v.data16.assign(v.voxel_count(), 0), v.data8.clear();
      for (size_t i = 0; i < v.voxel_count(); ++i) {
        const uint32_t value = uint32_t(i * 37 % (is16 ? 65521 : 251));
        if (is16) v.data16[i] = uint16_t(value);
        else v.data8[i] = uint8_t(value);
      }
      const Volume copy = v;
      PreparedVolume pv(std::move(v));
      const int cx = copy.dims[0] - 1, cy = copy.dims[1] - 1, cz = copy.dims[2] - 1;
      EXPECT_EQ(pv.redundant_bytes(), size_t(cx) * cy * cz * 8 * (is16 ? 2 : 1));
      const void* base = is16 ? static_cast<const void*>(pv.redundant16()) : static_cast<const void*>(pv.redundant8());
      EXPECT_EQ(reinterpret_cast<uintptr_t>(base) % 64, 0u);
      for (int z = 0; z < cz; ++z)
        for (int y = 0; y < cy; ++y)
          for (int x = 0; x < cx; ++x) {
            const size_t cell = (size_t(z) * cy + y) * cx + x;
            for (int k = 0; k < 8; ++k) {
              const uint32_t want = copy.stored(copy.index(x + (k & 1), y + (k >> 1 & 1), z + (k >> 2)));
              const uint32_t got = is16 ? pv.redundant16()[cell * 8 + k]
                                        : uint32_t(pv.redundant8()[cell] >> (8 * k) & 0xFF);
              ASSERT_EQ(got, want) << (is16 ? "uint16" : "uint8") << " cell " << x << "," << y << "," << z
                                   << " corner " << k;
            }
          }
    }
  }
}

TEST(Cancel, AChangedGenerationStopsTheFrame) {
  Scene s = scene_for("nested-spheres", Method::preint, 0.5, std::nullopt);
  std::atomic<uint64_t> gen{5};
  CancelToken tok{&gen, 4};  // already stale
  Frame f;
  Renderer r(2);
  RenderStats st = r.render(s, oblique(1), opts(Method::preint, 64, 64), f, &tok);
  EXPECT_TRUE(st.cancelled);
  CancelToken ok{&gen, 5};
  EXPECT_FALSE(r.render(s, oblique(1), opts(Method::preint, 64, 64), f, &ok).cancelled);
}

// [SECTION] Camera

TEST(Camera, AzimuthAndElevationZeroLooksDownMinusZWithImageXAlongWorldX) {
  // A bright blob at +x and a dimmer one at +y of an otherwise empty volume.
  Volume v;
  v.dims = {33, 33, 33};
  v.data8.assign(v.voxel_count(), 0);
  for (int z = 14; z <= 18; ++z)
    for (int y = 14; y <= 18; ++y) {
      for (int x = 26; x <= 30; ++x) v.data8[v.index(x, y, z)] = 200;  // +x
      for (int x = 14; x <= 18; ++x) v.data8[v.index(x, y + 12, z)] = 200;  // +y
    }
  auto pv = prepare(v);
  Scene s = make_scene(pv, test::constant_tf(0.5), Method::preint, 0.5, 100.0);
  RenderOptions o = opts(Method::preint, 33, 33);
  auto centroid = [&](const Frame& f, double& cx, double& cy) {
    double w = 0;
    cx = cy = 0;
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x) {
        double a = f.pixel(x, y)[3];
        cx += a * x, cy += a * y, w += a;
      }
    cx /= w, cy /= w;
  };
  OrbitParams p;
  p.ortho = true;
  Frame f = test::render(s, orbit_camera(p, v.bounding_radius()), o);
  // Expected: the +x blob right of centre, the +y blob above centre (row 0 = top).
  EXPECT_GT(f.pixel(16 + 8, 16)[3], 0.5f);
  EXPECT_LT(f.pixel(16 - 8, 16)[3], 0.01f);
  EXPECT_GT(f.pixel(16, 16 - 8)[3], 0.5f);
  EXPECT_LT(f.pixel(16, 16 + 8)[3], 0.01f);
  // Azimuth 90: camera on +x, so the +x blob sits in the middle and the +y blob above it.
  p.azimuth_deg = 90;
  Frame g = test::render(s, orbit_camera(p, v.bounding_radius()), o);
  double cx, cy;
  centroid(g, cx, cy);
  EXPECT_NEAR(cx, 16, 0.5);
  EXPECT_LT(cy, 16);
  // Elevation 90: looking down from +y; the +y blob is in the middle.
  p.azimuth_deg = 0, p.elevation_deg = 90;
  Frame h = test::render(s, orbit_camera(p, v.bounding_radius()), o);
  EXPECT_GT(h.pixel(16, 16)[3], 0.5f);
}

TEST(Camera, PerspectiveFramingFitsTheBoundingSphere) {
  Volume v = make_constant({17, 17, 17}, 100);
  auto pv = prepare(v);
  Scene s = make_scene(pv, test::constant_tf(0.5), Method::preint, 0.5, std::nullopt);
  OrbitParams p;
  Camera c = orbit_camera(p, v.bounding_radius());
  // The sphere touches the frustum: distance = R / sin(fov / 2).
  EXPECT_NEAR(length(c.position), v.bounding_radius() / std::sin(15 * 3.14159265358979323846 / 180), 1e-9);
  Frame f = test::render(s, c, opts(Method::preint, 64, 64));
  EXPECT_LT(f.pixel(0, 0)[3], 1e-6f);    // corners outside the box
  EXPECT_GT(f.pixel(32, 32)[3], 0.99f);  // centre through it
  // Zoom 2 fills more of the image.
  p.zoom = 2;
  Frame z = test::render(s, orbit_camera(p, v.bounding_radius()), opts(Method::preint, 64, 64));
  int covered1 = 0, covered2 = 0;
  for (int i = 0; i < 64 * 64; ++i) covered1 += f.rgba[size_t(i) * 4 + 3] > 0.5f, covered2 += z.rgba[size_t(i) * 4 + 3] > 0.5f;
  EXPECT_LT(covered1, 64 * 64 * 6 / 10);
  EXPECT_EQ(covered2, 64 * 64);  // at zoom 2 the front face fills the view
}

// [SECTION] Gradients built by several threads

// The shading layout and the magnitudes of a ramp big enough (2^20 voxels) to be built by
// several threads in z slabs (prepared_volume.cpp): every voxel, faces included (one-sided
// differences of a linear field are exact), holds its value and the one gradient per voxel
// times k; every magnitude (world units) is the top. Here, not in shading_test, because this
// executable has the threads label (the TSan pass).
TEST(ShadingLayout, RampGradientsInEveryVoxel) {
  Volume w;
  w.dims = {64, 128, 128};
  w.spacing = {1.0, 2.0, 0.5};
  w.is16 = true, w.source_type = SampleType::u16;
  w.data16.resize(w.voxel_count());
  for (int z = 0; z < w.dims[2]; ++z)
    for (int y = 0; y < w.dims[1]; ++y)
      for (int x = 0; x < w.dims[0]; ++x) w.data16[w.index(x, y, z)] = uint16_t(100 + 3 * x + 2 * y + 5 * z);
  auto pv = prepare(w);
  const double g[3] = {3 / 1.0, 2 / 2.0, 5 / 0.5}, len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  uint64_t want_dir = 0;
  const uint64_t* words = pv->shaded16();
  // Per voxel (3, 2, 5) times k = 2 j with the largest whole j that keeps 5 k within 32767:
  // j = 3276, k = 6552.
  EXPECT_EQ(pv->gradient_scale(), 6552.0);
  const int per_voxel[3] = {3, 2, 5};
  for (int a = 0; a < 3; ++a) want_dir |= uint64_t(uint16_t(int16_t(per_voxel[a] * 6552))) << (16 * (a + 1));
  const uint16_t* mags = pv->gradient_magnitude16();
  EXPECT_NEAR(pv->gradient_magnitude_max(), len, 1e-9);
  size_t bad = 0, bad_mag = 0;
  for (size_t i = 0; i < w.voxel_count(); ++i) {
    bad += words[i] != (want_dir | w.data16[i]);
    bad_mag += mags[i] != 65535;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(bad_mag, 0u);
}

// The stored gradients' quantisation (prepared_volume.h), on random data big enough (2^20
// voxels) to be built by several threads, the central differences (per voxel) computed here in
// double:
// - 8-bit, isotropic and anisotropic (the spacing does not enter): k = 2, and every gradient
//   whose components are at most 63.5 is stored as exactly 2 g; a larger one is shrunk to fit
//   (its largest component is +-127) and its components are within 0.5 of 2 g times that
//   shrink;
// - 16-bit, gradients up to about 2000: k = 2 j with the largest j that fits (14), exact,
//   nothing shrunk;
// - 16-bit, gradients past 16383.75: k = 32767 / the largest component, within 0.5, nothing
//   shrunk, the range filled.
TEST(ShadingLayout, StoredGradientsAreTheScaledCentralDifferencesWithinHalfAUnit) {
  for (int variant = 0; variant < 4; ++variant) {
    Volume w;
    w.dims = {128, 96, 88};
    w.spacing = variant == 0 || variant == 2 ? Vec3{1, 1, 1} : Vec3{0.7, 1.3, 2.5};  // no effect on k g
    w.is16 = variant >= 2;
    w.source_type = w.is16 ? SampleType::u16 : SampleType::u8;
    std::vector<uint32_t> raw(w.voxel_count());
    uint64_t state = 12345 + uint64_t(variant);
    for (size_t i = 0; i < raw.size(); ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      // A ramp along x with noise: gradients of every size, some over 63.5 (8-bit faces).
      const uint64_t noise = variant == 3 ? 20000 : variant == 2 ? 2000 : 100;
      raw[i] = uint32_t((i % 128) * (w.is16 ? 300 : 1) + (state >> 33) % noise);
    }
    if (w.is16) w.data16.assign(raw.begin(), raw.end());
    else w.data8.assign(raw.begin(), raw.end());
    auto pv = prepare(w);
    const int q_max = w.is16 ? 32767 : 127;
    const int n[3] = {w.dims[0], w.dims[1], w.dims[2]};
    auto gradient = [&](int x, int y, int z, double g[3]) {
      const int p[3] = {x, y, z};
      for (int a = 0; a < 3; ++a) {
        int lo[3] = {x, y, z}, hi[3] = {x, y, z};
        if (p[a] > 0) --lo[a];
        if (p[a] + 1 < n[a]) ++hi[a];
        g[a] = (double(w.stored(w.index(hi[0], hi[1], hi[2]))) - double(w.stored(w.index(lo[0], lo[1], lo[2])))) /
               (hi[a] - lo[a]);
      }
    };
    double top = 0;
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) {
          double g[3];
          gradient(x, y, z, g);
          for (double c : g) top = std::max(top, std::abs(c));
        }
    const double k = pv->gradient_scale();
    const double j = std::floor(q_max / (2 * top));
    EXPECT_NEAR(k, !w.is16 ? 2 : j >= 1 ? 2 * j : q_max / top, 1e-12 * k) << variant;
    if (variant == 2) {
      EXPECT_EQ(k, 14.0);
    }
    if (variant == 3) {
      EXPECT_LT(j, 1.0);
    }
    double worst = 0;
    int widest = 0;
    size_t shrunk = 0, inexact = 0, bad_top = 0;
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) {
          const size_t i = w.index(x, y, z);
          double g[3];
          gradient(x, y, z, g);
          int q[3];
          uint32_t value;
          if (w.is16) {
            const uint64_t word = pv->shaded16()[i];
            value = uint32_t(word & 0xFFFF);
            for (int a = 0; a < 3; ++a) q[a] = int16_t(uint16_t(word >> (16 * (a + 1))));
          } else {
            const uint32_t word = pv->shaded8()[i];
            value = word & 0xFF;
            for (int a = 0; a < 3; ++a) q[a] = int8_t(uint8_t(word >> (8 * (a + 1))));
          }
          ASSERT_EQ(value, w.stored(i)) << variant << " voxel " << i;
          const double big = std::max({std::abs(g[0]), std::abs(g[1]), std::abs(g[2])}) * k;
          // (The largest 16-bit component is q_max up to double rounding: not a shrink.)
          const bool over = big > q_max * (1 + 1e-12);
          const double f = over ? k * q_max / big : k;
          if (over) ++shrunk, bad_top += std::max({std::abs(q[0]), std::abs(q[1]), std::abs(q[2])}) != q_max;
          for (int a = 0; a < 3; ++a) {
            worst = std::max(worst, std::abs(q[a] - f * g[a]));
            widest = std::max(widest, std::abs(q[a]));
            if (!over) inexact += q[a] != std::round(k * g[a]) || std::abs(k * g[a] - q[a]) > 1e-9;
          }
        }
    EXPECT_LE(worst, 0.5 + 1e-9) << variant;
    EXPECT_EQ(bad_top, 0u) << variant;
    if (variant < 3) {
      EXPECT_EQ(inexact, 0u) << variant;  // k g exactly
    } else {
      EXPECT_GT(worst, 0.1) << variant;  // the rounding is seen
    }
    if (!w.is16) {
      EXPECT_GT(shrunk, 1000u) << variant;  // the faces' one-sided differences reach 99
    }
    if (variant != 2) {
      EXPECT_EQ(widest, q_max) << variant;  // the largest component fills the range
    }
    if (w.is16) {
      EXPECT_EQ(shrunk, 0u);
    }
  }
}

// [SECTION] Ground truth

TEST(Reference, ConvergesAsItsStepShrinks) {
  Scene s = scene_for("marschner-lobb", Method::reference, 0.5, std::nullopt);
  Camera cam = oblique(s.volume->volume().bounding_radius());
  RenderOptions o = opts(Method::reference, 24, 24);
  o.threads = 0;
  auto at = [&](double h) {
    o.reference_step = h;
    return test::render(s, cam, o);
  };
  Frame finest = at(1.0 / 64);
  double e2 = compare(at(0.5), finest).rmse, e4 = compare(at(0.25), finest).rmse, e8 = compare(at(0.125), finest).rmse;
  std::printf("reference RMSE vs h = 1/64: h=1/2 %.2e, 1/4 %.2e, 1/8 %.2e\n", e2, e4, e8);
  EXPECT_LT(e4, e2 * 0.5);
  EXPECT_LT(e8, e4 * 0.5);
  EXPECT_LT(e8, 2e-3);
}

TEST(Reference, PreIntegratedMethodsApproachItAsDShrinks) {
  for (Method m : {Method::preint_exact, Method::preint_full, Method::standard}) {
    double prev = 1e9;
    for (double d : {1.0, 0.5, 0.25}) {
      Scene s = scene_for("marschner-lobb", m, d, std::nullopt);
      Scene r = scene_for("marschner-lobb", Method::reference, d, std::nullopt);
      Camera cam = oblique(s.volume->volume().bounding_radius());
      RenderOptions o = opts(m, 24, 24);
      o.threads = 0;
      Frame img = test::render(s, cam, o);
      o.method = Method::reference;
      o.reference_step = 1.0 / 16;
      double e = compare(img, test::render(r, cam, o)).rmse;
      EXPECT_LT(e, prev * 1.05) << method_name(m) << " d " << d;
      prev = e;
    }
    EXPECT_LT(prev, 0.02) << method_name(m);
  }
}

TEST(Render, RejectsImpossibleOptions) {
  Scene s = scene_for("marschner-lobb", Method::preint, 0.5, std::nullopt);
  Frame f;
  Renderer r(1);
  RenderOptions o = opts(Method::preint, 0, 10);
  EXPECT_THROW(r.render(s, oblique(1), o, f), Error);
  o = opts(Method::preint_full);
  EXPECT_THROW(r.render(s, oblique(1), o, f), Error);  // scene has no 2D table
}

}  // namespace
}  // namespace tauview
