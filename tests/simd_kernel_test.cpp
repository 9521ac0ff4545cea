// SIMD tile kernels against the scalar reference loop (kernel.h).
//
// Metric: max per-channel absolute difference of premultiplied RGBA in [0, 1]. Issue 5 allows
// 1/255; we hold the kernels far tighter, because a 1/255 bound would not notice a wrong
// kMinDelta limit (0.0015) or a swapped lerp order:
// every method 1e-6. By design the kernels are bit-exact (the vector code performs the scalar
// code's float operations in the same order, both built with -ffp-contract=off, and 1 - exp(-x)
// is alpha.h's polynomial on both sides; measured differences are 0); the bound only leaves
// room for a compiler that rounds a float->double conversion differently.
// On failure the two images and an amplified difference are written to the test output dir.
// Every ISA this CPU supports is tested; the others are skipped by name.
// Built twice (tests/simd.cmake): simd_kernel_test (label render) has everything but the
// threaded test; simd_threads_test (labels render, threads: run under TSan) has only that one.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "error.h"
#include "io/volume_io.h"
#include "kernel.h"
#include "render.h"
#include "test_util.h"
#include "volume.h"

namespace tauview {
namespace {

// The Table 1 TF shape (zero below 32, a thin shell near 60, a ramp to 255), sharp enough that
// rounding or interpolation differences would show.
const char* kTf = R"({"unit_distance": 1.0,
  "opacity": [[0, 0.0], [32, 0.0], [52, 0.0], [60, 0.35], [68, 0.0], [110, 0.05], [180, 0.3], [255, 0.6]],
  "color": [[0, 0.0, 0.0, 1.0], [60, 0.1, 0.4, 1.0], [110, 0.1, 0.9, 0.3], [180, 1.0, 0.9, 0.1], [255, 1.0, 0.2, 0.1]]})";

// A denser TF (ERT triggers on most rays).
const char* kOpaqueTf = R"({"unit_distance": 1.0,
  "opacity": [[0, 0.0], [40, 0.0], [90, 0.8], [255, 0.95]],
  "color": [[0, 1.0, 0.0, 0.0], [128, 0.2, 1.0, 0.3], [255, 0.1, 0.2, 1.0]]})";

// Marschner-Lobb stored as uint16 (value = stored / 257, so the same TF applies).
Volume to_u16(const Volume& v8) {
  Volume v = v8;
  v.is16 = true;
  v.source_type = SampleType::u16;
  v.data16.resize(v8.data8.size());
  for (size_t i = 0; i < v8.data8.size(); ++i) v.data16[i] = uint16_t(v8.data8[i] * 257 + (i % 7) * 11);
  v.data8.clear();
  v.value_scale = 1.0 / 257.0;
  return v;
}

struct Case {
  std::string name;
  std::shared_ptr<const PreparedVolume> volume;
  const char* tf;
  double step;
  std::optional<double> threshold;
  OrbitParams orbit;
  int width, height;
  float ert;
};

std::shared_ptr<const PreparedVolume> prepared(const std::string& which) {
  static std::shared_ptr<const PreparedVolume> ml, spheres, ml16, ramp16;
  if (which == "ml") {
    if (!ml) ml = std::make_shared<PreparedVolume>(make_builtin("marschner-lobb"));
    return ml;
  }
  if (which == "spheres") {
    if (!spheres) spheres = std::make_shared<PreparedVolume>(make_builtin("nested-spheres"));
    return spheres;
  }
  if (which == "ml16") {
    if (!ml16) ml16 = std::make_shared<PreparedVolume>(to_u16(make_builtin("marschner-lobb")));
    return ml16;
  }
  if (!ramp16) ramp16 = std::make_shared<PreparedVolume>(make_ramp_x({40, 33, 27}, 0, 60000, true));
  return ramp16;
}

std::vector<Case> cases() {
  OrbitParams front;
  OrbitParams oblique;
  oblique.azimuth_deg = 37, oblique.elevation_deg = -61, oblique.zoom = 1.3;
  OrbitParams ortho;
  ortho.azimuth_deg = 123, ortho.elevation_deg = 20, ortho.ortho = true;
  OrbitParams table1;
  table1.elevation_deg = 20;
  OrbitParams ramp_view;
  ramp_view.azimuth_deg = 80, ramp_view.elevation_deg = 10;
  std::vector<Case> list = {
      {"ml-table1", prepared("ml"), kTf, 0.9, 32.0, table1, 37, 23, 0.004f},
      {"ml-oblique-fine", prepared("ml"), kTf, 0.45, 32.0, oblique, 33, 29, 0.004f},
      {"ml-ortho-no-threshold-no-ert", prepared("ml"), kTf, 0.7, std::nullopt, ortho, 41, 19, 0.0f},
      {"ml-opaque-ert", prepared("ml"), kOpaqueTf, 1.3, 20.0, front, 24, 24, 0.02f},
      {"spheres", prepared("spheres"), kTf, 0.9, 32.0, oblique, 37, 23, 0.004f},
      {"ml-u16", prepared("ml16"), kTf, 0.9, 32.0, table1, 37, 23, 0.004f},
      {"ramp-u16-ortho", prepared("ramp16"), kOpaqueTf, 0.8, std::nullopt, ortho, 29, 31, 0.0f},
      {"ramp-u16-side", prepared("ramp16"), kTf, 0.6, 30.0, ramp_view, 23, 37, 0.004f},
  };
  // The paper's Table 1 volume when the shared data is present (the built-ins cover the rest).
  std::string neghip;
  if (test::shared_file("data/neghip_64x64x64_uint8.raw", neghip)) {
    static std::shared_ptr<const PreparedVolume> v;
    if (!v) {
      RawOptions ro;
      ro.dims = std::array<int64_t, 3>{64, 64, 64};
      v = std::make_shared<PreparedVolume>(load_volume(neghip, ro));
    }
    OrbitParams view;
    view.azimuth_deg = 200, view.elevation_deg = 20;
    list.push_back({"neghip", v, kTf, 0.9, 32.0, view, 40, 40, 0.004f});
  }
  return list;
}

[[maybe_unused]] const Isa kIsas[] = {Isa::sse4, Isa::avx2, Isa::avx512};
[[maybe_unused]] const Method kMethods[] = {Method::standard, Method::preint, Method::preint_simple, Method::preint_exact,
                     Method::preint_full};

struct Rendered {
  Frame frame;
  RenderStats stats;
};

Rendered render(Renderer& r, const Scene& scene, const Case& k, Method m, Isa isa, bool ess, Layout layout,
                bool nominal = true) {
  RenderOptions o;
  o.nominal = nominal;
  o.method = m;
  o.width = k.width, o.height = k.height;
  o.ert = k.ert;
  o.ess = ess;
  o.isa = isa;
  o.layout = layout;
  Rendered out;
  out.stats = r.render(scene, orbit_camera(k.orbit, scene.volume->volume().bounding_radius()), o, out.frame);
  return out;
}

double max_diff(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.rgba.size(), b.rgba.size());
  double d = 0;
  for (size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i)
    d = std::max(d, double(std::abs(a.rgba[i] - b.rgba[i])));
  return d;
}

[[maybe_unused]] double tolerance(Method) { return 1e-6; }

#ifndef TAUVIEW_SIMD_THREADS_ONLY
class SimdKernel : public ::testing::TestWithParam<std::tuple<Isa, Method>> {
 protected:
  void SetUp() override {
    isa_ = std::get<0>(GetParam());
    method_ = std::get<1>(GetParam());
    if (!cpu_supports(isa_)) GTEST_SKIP() << "this CPU does not support " << isa_name(isa_);
    if (!isa_available(isa_)) GTEST_SKIP() << "this build has no " << isa_name(isa_) << " kernel";
  }
  Isa isa_ = Isa::scalar;
  Method method_ = Method::preint;
};

// Every scene, both layouts, ESS on and off: the ISA's image equals the scalar loop's.
TEST_P(SimdKernel, MatchesScalarReference) {
  Renderer r(1);
  for (const Case& k : cases()) {
    Scene scene = make_scene(k.volume, parse_tf(k.tf, "tf"), method_, k.step, k.threshold);
    for (bool ess : {false, true})
      for (Layout layout : {Layout::plain, Layout::redundant}) {
        SCOPED_TRACE(k.name + (ess ? " ess" : " no-ess") + " " + layout_name(layout));
        Rendered ref = render(r, scene, k, method_, Isa::scalar, ess, layout);
        Rendered got = render(r, scene, k, method_, isa_, ess, layout);
        EXPECT_EQ(got.stats.isa, isa_);
        const double diff = max_diff(ref.frame, got.frame);
        EXPECT_LE(diff, tolerance(method_));
        if (diff > tolerance(method_))
          test::write_failure_images(std::string("simd_") + isa_name(isa_) + "_" + method_name(method_) + "_" +
                                         k.name + (ess ? "_ess_" : "_") + layout_name(layout),
                                     got.frame, ref.frame);
        // Both count the same nominal samples; the SIMD kernel samples straight through the
        // gaps between ESS spans, so it may take more samples, never fewer than without ESS.
        EXPECT_NEAR(got.stats.nominal_samples, ref.stats.nominal_samples, 1e-6 * ref.stats.nominal_samples);
        if (ess) {
          EXPECT_GE(got.stats.samples, ref.stats.samples);
        } else {
          EXPECT_EQ(got.stats.samples, ref.stats.samples);
        }
        // Guard against a vacuous comparison: the scene must show something.
        double alpha_sum = 0;
        for (size_t i = 3; i < ref.frame.rgba.size(); i += 4) alpha_sum += ref.frame.rgba[i];
        EXPECT_GT(alpha_sum, 0.5) << "scene renders (nearly) empty";
      }
  }
}

// Empty-space skipping never changes a pixel of the SIMD image.
TEST_P(SimdKernel, EssOnOffIdentical) {
  Renderer r(1);
  for (const Case& k : cases()) {
    Scene scene = make_scene(k.volume, parse_tf(k.tf, "tf"), method_, k.step, k.threshold);
    for (Layout layout : {Layout::plain, Layout::redundant}) {
      SCOPED_TRACE(k.name + " " + layout_name(layout));
      Rendered on = render(r, scene, k, method_, isa_, true, layout);
      Rendered off = render(r, scene, k, method_, isa_, false, layout);
      EXPECT_EQ(max_diff(on.frame, off.frame), 0.0);
    }
  }
}

// The ESS screen coverage (render.cpp) skips the macrocell walk of packets that no non-empty
// cell projects onto. Small blobs far off the volume's centre, seen panned, zoomed, obliquely
// and in ortho through anisotropic voxels, put most packets outside and a few partly inside
// a cell's projection: a coverage rectangle that is too small drops rays that meet data, which
// the ESS-off image and the scalar loop would show.
TEST(SimdEssCoverage, OffCentreBlobsMatchWithoutEss) {
  Volume v = make_constant({48, 40, 36}, 0);
  v.spacing = {1.0, 1.3, 0.8};
  auto blob = [&](int x0, int y0, int z0, int r, uint8_t value) {
    for (int z = z0 - r; z <= z0 + r; ++z)
      for (int y = y0 - r; y <= y0 + r; ++y)
        for (int x = x0 - r; x <= x0 + r; ++x) v.data8[v.index(x, y, z)] = value;
  };
  blob(4, 5, 31, 2, 200);    // a corner
  blob(40, 33, 6, 1, 120);   // the opposite corner, small
  blob(24, 2, 18, 1, 255);   // on a face
  auto pv = std::make_shared<PreparedVolume>(std::move(v));
  Renderer r(1);
  int checked = 0;
  for (Isa isa : kIsas) {
    if (!cpu_supports(isa) || !isa_available(isa)) continue;
    for (int view = 0; view < 4; ++view) {
      OrbitParams o;
      o.azimuth_deg = 17 + 71 * view, o.elevation_deg = -35 + 23 * view;
      o.zoom = view == 2 ? 1.9 : 1.0;
      o.ortho = view == 3;
      o.pan_x = view == 1 ? 0.13 : 0.0, o.pan_y = view == 1 ? -0.08 : 0.0;
      Case k{"blobs", pv, kOpaqueTf, 0.7, 30.0, o, 61, 47, 0.004f};
      Scene scene = make_scene(pv, parse_tf(k.tf, "tf"), Method::preint, k.step, k.threshold);
      SCOPED_TRACE(std::string(isa_name(isa)) + " view " + std::to_string(view));
      Rendered on = render(r, scene, k, Method::preint, isa, true, Layout::plain);
      Rendered off = render(r, scene, k, Method::preint, isa, false, Layout::plain);
      Rendered ref = render(r, scene, k, Method::preint, Isa::scalar, true, Layout::plain);
      EXPECT_EQ(max_diff(on.frame, off.frame), 0.0);
      EXPECT_LE(max_diff(on.frame, ref.frame), 1e-6);
      // Without the nominal count, the packets the coverage clears are not even set up: the
      // same image and samples, no count.
      Rendered uncounted = render(r, scene, k, Method::preint, isa, true, Layout::plain, false);
      EXPECT_EQ(max_diff(on.frame, uncounted.frame), 0.0);
      EXPECT_EQ(on.stats.samples, uncounted.stats.samples);
      EXPECT_GT(on.stats.nominal_samples, 0.0);
      EXPECT_EQ(uncounted.stats.nominal_samples, 0.0);
      // Not vacuous: the blobs show, and skipping took far fewer samples than marching all rays.
      double alpha_sum = 0;
      for (size_t i = 3; i < on.frame.rgba.size(); i += 4) alpha_sum += on.frame.rgba[i];
      EXPECT_GT(alpha_sum, 1.0);
      EXPECT_LT(on.stats.samples * 4, off.stats.samples);
      ++checked;
    }
  }
  if (!checked) GTEST_SKIP() << "no SIMD kernel on this CPU";
}

// ess_coverage() directly: for every pixel's ray (Camera::ray, in double) and every non-empty
// macrocell the ray passes through, the pixel's block is covered and its t range holds the ray's
// whole stretch inside that cell. A range from corner distances only, or one not widened against
// rounding, fails here (the image test above cannot see slack smaller than a cell's margin).
TEST(SimdEssCoverage, BlockRangesHoldEveryCellTheirRaysCross) {
  Volume v = make_constant({48, 40, 36}, 0);
  v.spacing = {1.0, 1.3, 0.8};
  for (int z = 16; z < 24; ++z)
    for (int y = 8; y < 16; ++y)
      for (int x = 24; x < 32; ++x) v.data8[v.index(x, y, z)] = 200;
  v.data8[v.index(3, 35, 4)] = 255;
  auto pv = std::make_shared<PreparedVolume>(std::move(v));
  Scene scene = make_scene(pv, parse_tf(kOpaqueTf, "tf"), Method::preint, 0.7, 30.0);
  const EmptySpaceMap& m = *scene.ess;
  ASSERT_GT(m.empty_count, 0u);
  ASSERT_LT(m.empty_count, size_t(m.gx) * m.gy * m.gz);
  const Volume& vol = pv->volume();
  int crossings = 0;
  for (int view = 0; view < 5; ++view) {
    OrbitParams o;
    o.azimuth_deg = 90.0 * (view % 4), o.elevation_deg = view == 4 ? 89.0 : 0.0;  // face-on views
    o.zoom = view == 1 ? 2.5 : 1.0;
    o.ortho = view == 2;
    o.pan_x = view == 3 ? 0.2 : 0.0;
    KernelContext c;
    c.ess = &m;
    c.camera = orbit_camera(o, vol.bounding_radius());
    c.opts.width = 61, c.opts.height = 47;
    for (int a = 0; a < 3; ++a) c.spacing[a] = vol.spacing[a], c.box_min[a] = -0.5 * vol.extent()[a];
    Coverage coverage;
    ASSERT_TRUE(ess_coverage(c, coverage));
    ASSERT_EQ(coverage.cell, m.cell) << "projected from the map's own cells";
    const std::vector<float>& cov = coverage.ranges;
    const int bw = (c.opts.width + kCoverageBlock - 1) / kCoverageBlock;
    for (int py = 0; py < c.opts.height; ++py)
      for (int px = 0; px < c.opts.width; ++px) {
        Vec3 org, dir;
        c.camera.ray(px, py, c.opts.width, c.opts.height, org, dir);
        const float* e = &cov[(size_t(py / kCoverageBlock) * bw + px / kCoverageBlock) * 2];
        for (int cz = 0; cz < m.gz; ++cz)
          for (int cy = 0; cy < m.gy; ++cy)
            for (int cx = 0; cx < m.gx; ++cx) {
              if (m.is_empty(cx, cy, cz)) continue;
              const int cell[3] = {cx, cy, cz};
              double t0 = -1e300, t1 = 1e300;
              for (int a = 0; a < 3; ++a) {  // slab test in world space against the cell box
                const double lo = c.box_min[a] + cell[a] * m.cell * c.spacing[a];
                const double hi = lo + m.cell * c.spacing[a];
                if (std::abs(dir[a]) < 1e-12) {
                  if (org[a] < lo || org[a] > hi) t0 = 1e300;
                  continue;
                }
                double ta = (lo - org[a]) / dir[a], tb = (hi - org[a]) / dir[a];
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta), t1 = std::min(t1, tb);
              }
              if (!(t1 > t0 + 1e-6)) continue;
              ++crossings;
              SCOPED_TRACE("view " + std::to_string(view) + " pixel " + std::to_string(px) + "," +
                           std::to_string(py) + " cell " + std::to_string(cx) + "," + std::to_string(cy) + "," +
                           std::to_string(cz));
              ASSERT_LE(e[0], t0);
              ASSERT_GE(e[1], t1);
            }
      }
  }
  EXPECT_GT(crossings, 1000);
}

std::string param_name(const ::testing::TestParamInfo<std::tuple<Isa, Method>>& p) {
  std::string n = std::string(isa_name(std::get<0>(p.param))) + "_" + method_name(std::get<1>(p.param));
  for (char& ch : n)
    if (ch == '-') ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(AllIsas, SimdKernel, ::testing::Combine(::testing::ValuesIn(kIsas), ::testing::ValuesIn(kMethods)),
                         param_name);

#endif  // TAUVIEW_SIMD_THREADS_ONLY

// Tiles are handed out dynamically: 1 and 2 threads must give the same image (short: TSan).
#ifdef TAUVIEW_SIMD_THREADS_ONLY
TEST(SimdKernelThreads, OneAndTwoThreadsIdentical) {
  Isa isa = best_isa();
  if (isa == Isa::scalar) GTEST_SKIP() << "no SIMD kernel on this CPU";
  Case k = cases()[0];
  k.width = 45, k.height = 37;
  Scene scene = make_scene(k.volume, parse_tf(k.tf, "tf"), Method::preint, k.step, k.threshold);
  Renderer one(1), two(2);
  Rendered a = render(one, scene, k, Method::preint, isa, true, Layout::redundant);
  Rendered b = render(two, scene, k, Method::preint, isa, true, Layout::redundant);
  EXPECT_EQ(max_diff(a.frame, b.frame), 0.0);
  EXPECT_EQ(a.stats.samples, b.stats.samples);
}
#endif

#ifndef TAUVIEW_SIMD_THREADS_ONLY
// Forcing an ISA the CPU lacks is an input error, not a crash; `auto` picks an available one.
TEST(SimdKernelIsa, UnsupportedIsaThrows) {
  Scene scene = make_scene(prepared("ramp16"), parse_tf(kTf, "tf"), Method::preint, 1.0, std::nullopt);
  Renderer r(1);
  RenderOptions o;
  o.width = 4, o.height = 4;
  Frame f;
  o.isa = Isa::automatic;
  RenderStats st = r.render(scene, orbit_camera({}, scene.volume->volume().bounding_radius()), o, f);
  EXPECT_EQ(st.isa, best_isa());
  bool tested = false;
  for (Isa isa : kIsas) {
    o.isa = isa;
    if (isa_available(isa)) {
      EXPECT_NO_THROW(r.render(scene, Camera{}, o, f)) << isa_name(isa);
    } else {
      EXPECT_THROW(r.render(scene, Camera{}, o, f), Error) << isa_name(isa);
      tested = true;
    }
  }
  if (!tested) GTEST_SKIP() << "this CPU supports every ISA (sse4, avx2, avx512): nothing to reject";
}

#endif  // TAUVIEW_SIMD_THREADS_ONLY

}  // namespace
}  // namespace tauview
