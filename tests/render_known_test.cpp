// The renderer against answers worked out independently of it: each method's colour on a
// constant slab in closed form, the error bound of early ray termination, path lengths through
// a perspective camera from ray-box geometry, a threshold on 16-bit data in data units, and a
// randomised differential test (every SIMD ISA against the scalar loop; every method converging
// to `reference` as d shrinks). Metric: absolute difference of premultiplied RGBA in [0, 1].
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "alpha.h"
#include "render.h"
#include "test_util.h"

namespace tauview {
namespace {

using test::kTableMethods;
using test::ortho_z;
using test::prepare;

RenderOptions opts(Method m, int w, int h, Isa isa = Isa::scalar) {
  RenderOptions o = test::scalar_options(m, w, h);
  o.isa = isa;
  o.reference_step = 1.0 / 8;
  return o;
}

// [SECTION] Colour on a constant slab

// 17^3 voxels of one value, seen along z: the central rays cross L = 16 of constant material
// with extinction tau and colour c = (1, 0.5, 0.25); N = L / d whole segments of x = tau d.
//  standard, preint-full, reference: C = c (1 - exp(-tau L))
//  preint-exact (eq. (2) colour c x per segment, alpha 1 - exp(-x)): C = c x (1 - exp(-tau L)) / (1 - exp(-x))
//  preint (the same colour, alpha a4 = the four lines at x): C = c x (1 - (1 - a4)^N) / a4
//  preint-simple (colour c x, alpha min(x, 1)): C = c (1 - (1 - x)^N)
TEST(SlabColour, EveryMethodMatchesItsClosedForm) {
  Volume v = make_constant({17, 17, 17}, 100);
  auto pv = prepare(v);
  const double a = 0.15, tau = -std::log(1 - a), L = 16;
  const double c[3] = {1, 0.5, 0.25};
  for (double d : {1.0, 0.5, 0.25}) {
    const double x = tau * d, n = L / d, exact = 1 - std::exp(-tau * L);
    const double a4 = alpha_four_lines(float(x));
    for (Method m : {Method::standard, Method::preint, Method::preint_simple, Method::preint_exact,
                     Method::preint_full, Method::reference}) {
      double want = exact, want_alpha = exact, tol = 2e-5;
      if (m == Method::preint_exact) want = x * exact / (1 - std::exp(-x));
      if (m == Method::preint) want_alpha = 1 - std::pow(1 - a4, n), want = x * want_alpha / a4, tol = 1e-4;
      if (m == Method::preint_simple) want_alpha = want = 1 - std::pow(1 - x, n);
      if (m == Method::preint_full || m == Method::reference) tol = 1e-4;
      Scene s = make_scene(pv, test::constant_tf(a), m, d, std::nullopt);
      Frame f = test::render(s, ortho_z(v.bounding_radius()), opts(m, 9, 9));
      const float* px = f.pixel(4, 4);
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(px[ch], c[ch] * want, tol) << method_name(m) << " d " << d << " ch " << ch;
      EXPECT_NEAR(px[3], want_alpha, tol) << method_name(m) << " d " << d;
    }
  }
}

// [SECTION] Segments shorter than a table entry (preint-full's error floor)

// A ramp along x (60 + 2x, 33 voxels) seen along z: every ray meets one value s, its x
// interpolated between the voxels' integers, over L = 16, so each segment has s_f = s_b and the
// ground truth is c (1 - exp(-tau(s) L)) at any d (the `reference`, exact here: tau is constant
// along each ray). preint-full reads its 2D table's diagonal bilinearly between entries. When the
// diagonal held the cell to the right (the TF half an entry up), that read took the TF a
// quarter to a half entry too high, an error that did not shrink with d: 0.0024 (largest
// channel difference) at every d from 1 to 0.125 here, the floor of about 0.0012 RMSE on bonsai
// (docs/lighting.md). With the TF's own value at each entry the read is exact for a linear tau;
// what is left is the TF's curvature within an entry and float rounding: measured at most
// 3.5e-6 for d = 1 .. 0.125 (standard, whose point table is read the same way: 7e-6).
// Tolerance 5e-5: 48x below the old error, 7x above what is left.
TEST(ShortSegments, PreintFullIsExactOnARampSeenAcross) {
  Volume v = make_ramp_x({33, 9, 17}, 60, 124);
  auto pv = prepare(v);
  TransferFunction tf;
  tf.opacity = {{0, 0.0}, {40, 0.0}, {200, 0.6}, {255, 0.6}};  // 0.075 .. 0.32 over the ramp
  tf.color = {{0, 1, 0.5, 0.25}, {255, 1, 0.5, 0.25}};
  const Camera cam = ortho_z(v.bounding_radius());
  Frame ref = test::render(make_scene(pv, tf, Method::reference, 0.5, std::nullopt), cam, opts(Method::reference, 96, 12));
  for (Method m : {Method::preint_full, Method::standard})
    for (double d : {1.0, 0.5, 0.25, 0.125}) {
      Frame f = test::render(make_scene(pv, tf, m, d, std::nullopt), cam, opts(m, 96, 12));
      EXPECT_LT(test::compare(f, ref).max, 5e-5) << method_name(m) << " d " << d;
    }
}

// [SECTION] Early ray termination

// A ray stops once its translucency T drops below ert; what it leaves out is T times what the
// rest of the ray would have added. Opacity: at most T < ert. Colour: at most T for the methods
// whose colour per segment is c alpha (standard, preint-full; colours <= 1), and T x / (1 - e^-x)
// for the eq. (2) colour c x (preint, preint-exact), x = tau d at most tau_max d here.
// (`reference` is ground truth and does not terminate early.)
TEST(Ert, ErrorIsBoundedByTheThresholdPerChannel) {
  auto pv = test::spheres();
  TransferFunction tf;
  tf.opacity = {{0, 0.0}, {60, 0.3}, {140, 0.6}, {255, 0.9}};
  tf.color = {{0, 1, 1, 1}, {128, 1, 0.4, 0.1}, {255, 0.2, 0.5, 1}};
  OrbitParams p;
  p.azimuth_deg = 25, p.elevation_deg = 15;
  Camera cam = orbit_camera(p, pv->volume().bounding_radius());
  const double d = 0.5, x_max = -std::log(1 - 0.9) * d, eq2 = x_max / (1 - std::exp(-x_max));
  for (Method m : {Method::standard, Method::preint_full, Method::preint, Method::preint_exact}) {
    const double colour_factor = (m == Method::preint || m == Method::preint_exact) ? eq2 : 1.0;
    Scene s = make_scene(pv, tf, m, d, std::nullopt);
    RenderOptions o = opts(m, 48, 48, Isa::automatic);
    Frame full = test::render(s, cam, o);
    for (float ert : {0.004f, 0.05f}) {
      o.ert = ert;
      Frame cut = test::render(s, cam, o);
      float worst_rgb = 0, worst_a = 0;
      for (size_t i = 0; i < full.rgba.size(); ++i) {
        float e = std::abs(full.rgba[i] - cut.rgba[i]);
        if (i % 4 == 3) worst_a = std::max(worst_a, e);
        else worst_rgb = std::max(worst_rgb, e);
      }
      EXPECT_LE(worst_a, ert + 1e-6f) << method_name(m) << " ert " << ert;
      EXPECT_LE(worst_rgb, ert * colour_factor + 1e-6) << method_name(m) << " ert " << ert;
      EXPECT_GT(worst_a, 0.0f) << method_name(m) << ": ERT never cut a ray (the scene is too thin to test it)";
    }
  }
}

// [SECTION] Perspective path length

// The in-box length of the ray through normalised device coordinates (nx, ny), from the camera
// conventions in camera.h and a slab test against the box [-h, h].
double box_length(const Camera& c, double aspect, double nx, double ny, Vec3 h) {
  const double sx = nx * aspect * c.half_extent, sy = ny * c.half_extent;
  Vec3 o = c.position, dir = c.forward + c.right * sx + c.up * sy;
  const double len = std::sqrt(dot(dir, dir));
  dir = dir * (1 / len);
  double t0 = -1e30, t1 = 1e30;
  const double oa[3] = {o.x, o.y, o.z}, da[3] = {dir.x, dir.y, dir.z}, ha[3] = {h.x, h.y, h.z};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(da[k]) < 1e-15) {
      if (std::abs(oa[k]) > ha[k]) return 0;
      continue;
    }
    double a = (-ha[k] - oa[k]) / da[k], b = (ha[k] - oa[k]) / da[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a), t1 = std::min(t1, b);
  }
  return t1 > t0 ? t1 - t0 : 0;
}

TEST(PerspectivePath, NominalCountAndSlabAlphaFollowTheGeometry) {
  Volume v = make_constant({17, 13, 9}, 100);
  v.spacing = {1, 1.5, 2};  // box 16 x 18 x 16
  auto pv = prepare(v);
  const Vec3 h = v.extent() * 0.5;
  const double a = 0.1, tau = -std::log(1 - a), d = 0.5;
  const int w = 40, ht = 30;
  for (auto [az, el, zoom] : {std::tuple{0.0, 0.0, 1.0}, {30.0, 20.0, 1.3}, {-70.0, -35.0, 2.0}}) {
    OrbitParams p;
    p.azimuth_deg = az, p.elevation_deg = el, p.zoom = zoom;
    Camera cam = orbit_camera(p, v.bounding_radius());
    Scene s = make_scene(pv, test::constant_tf(a), Method::preint_exact, d, std::nullopt);
    Frame f;
    Renderer r(1);
    RenderStats st = r.render(s, cam, opts(Method::preint_exact, w, ht), f);
    const double aspect = double(w) / ht;
    double nominal = 0;
    int checked = 0;
    for (int y = 0; y < ht; ++y)
      for (int x = 0; x < w; ++x) {
        const double nx = 2 * (x + 0.5) / w - 1, ny = 1 - 2 * (y + 0.5) / ht;
        const double len = box_length(cam, aspect, nx, ny, h);
        nominal += len / d;
        // Per pixel where the length hardly changes within the pixel (away from edges).
        double lo = len, hi = len;
        for (double ox : {-1.0, 1.0})
          for (double oy : {-1.0, 1.0}) {
            double l = box_length(cam, aspect, nx + ox / w, ny + oy / ht, h);
            lo = std::min(lo, l), hi = std::max(hi, l);
          }
        // Checked away from the box's silhouette, within half of how much the expected alpha
        // varies across +-1 pixel (so a sub-pixel difference in where the ray starts cannot
        // matter) plus 5e-5.
        const double spread = std::exp(-tau * lo) - std::exp(-tau * hi);
        if (len > 0 && spread < 0.02) {
          EXPECT_NEAR(f.pixel(x, y)[3], 1 - std::exp(-tau * len), 5e-5 + 0.5 * spread)
              << "pixel " << x << "," << y << " az " << az;
          ++checked;
        }
      }
    EXPECT_NEAR(st.nominal_samples, nominal, 2e-3 * nominal) << "az " << az;
    EXPECT_GT(checked, w * ht / 16) << "az " << az;
  }
}

// [SECTION] Threshold on 16-bit data

// A 16-bit ramp 1000..4200 along x seen along z: each ray meets one data value v, so with a
// threshold t in data units it is skipped when v < t and otherwise crosses L = 8 of constant
// extinction: alpha = 0 or 1 - exp(-tau L). standard and reference, same threshold.
TEST(Threshold, SixteenBitDataInDataUnits) {
  Volume v = make_ramp_x({33, 9, 9}, 1000, 4200, true);
  auto pv = prepare(v);
  TransferFunction tf;
  const double a = 0.2, tau = -std::log(1 - a);
  tf.opacity = {{0, a}, {65535, a}};
  tf.color = {{0, 1, 1, 1}, {65535, 1, 1, 1}};
  const double t = 2600;
  const int w = 64;
  for (Method m : {Method::standard, Method::preint_exact, Method::reference}) {
    Scene s = make_scene(pv, tf, m, 0.5, t, DataWindow{0, 65535}, 4096);
    Frame f = test::render(s, ortho_z(v.bounding_radius()), opts(m, w, w));
    // The ortho view spans the bounding sphere's diameter; the box spans x in [-16, 16].
    const double half = v.bounding_radius();
    int on = 0, off = 0;
    for (int x = 0; x < w; ++x) {
      const double wx = (2 * (x + 0.5) / w - 1) * half;
      if (std::abs(wx) > 15.5) continue;
      const double value = 1000 + (wx + 16) / 32 * 3200;
      if (std::abs(value - t) < 60) continue;  // the pixel's neighbourhood straddles t
      const float alpha = f.pixel(x, w / 2)[3];
      if (value < t) {
        EXPECT_EQ(alpha, 0.0f) << method_name(m) << " value " << value;
        ++off;
      } else {
        EXPECT_NEAR(alpha, 1 - std::exp(-tau * 8), 1e-4) << method_name(m) << " value " << value;
        ++on;
      }
    }
    EXPECT_GT(on, 5);
    EXPECT_GT(off, 5);
  }
}

// [SECTION] Randomised differential test

struct RandomScene {
  Volume volume;
  TransferFunction tf;
  OrbitParams orbit;
  double step;
  std::optional<double> threshold;
};

RandomScene random_scene(std::mt19937& rng) {
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  RandomScene r;
  Volume& v = r.volume;
  v.dims = {int(uni(5, 14)), int(uni(5, 14)), int(uni(5, 14))};
  v.spacing = {uni(0.5, 2), uni(0.5, 2), uni(0.5, 2)};
  v.data8.resize(v.voxel_count());
  // A few random blobs: smooth data with empty space around them.
  struct Blob { double x, y, z, r, peak; };
  std::vector<Blob> blobs;
  for (int i = 0; i < 3; ++i)
    blobs.push_back({uni(0, v.dims[0]), uni(0, v.dims[1]), uni(0, v.dims[2]), uni(1.5, 4), uni(80, 255)});
  for (int z = 0; z < v.dims[2]; ++z)
    for (int y = 0; y < v.dims[1]; ++y)
      for (int x = 0; x < v.dims[0]; ++x) {
        double s = 0;
        for (auto& b : blobs) {
          double d2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) + (z - b.z) * (z - b.z);
          s += b.peak * std::exp(-d2 / (b.r * b.r));
        }
        v.data8[v.index(x, y, z)] = uint8_t(std::min(255.0, s));
      }
  r.tf.opacity = {{0, 0}, {uni(20, 90), uni(0, 0.3)}, {uni(100, 200), uni(0.1, 0.6)}, {255, uni(0, 0.8)}};
  r.tf.color = {{0, uni(0, 1), uni(0, 1), uni(0, 1)}, {uni(50, 200), uni(0, 1), uni(0, 1), uni(0, 1)},
                {255, uni(0, 1), uni(0, 1), uni(0, 1)}};
  r.orbit.azimuth_deg = uni(-180, 180), r.orbit.elevation_deg = uni(-80, 80), r.orbit.zoom = uni(0.8, 2);
  r.orbit.ortho = uni(0, 1) < 0.3;
  r.step = uni(0.3, 1.5);
  if (uni(0, 1) < 0.5) r.threshold = uni(10, 120);
  return r;
}

// Every SIMD ISA the machine has gives the scalar loop's image (1e-6: the kernels share one
// source; see simd_kernel_test.cpp), on random scenes, thresholds and cameras.
TEST(RandomDifferential, EverySimdIsaMatchesTheScalarLoop) {
  std::mt19937 rng(20261218);
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    RandomScene rs = random_scene(rng);
    auto pv = prepare(rs.volume);
    Camera cam = orbit_camera(rs.orbit, rs.volume.bounding_radius());
    for (Method m : kTableMethods) {
      Scene s = make_scene(pv, rs.tf, m, rs.step, rs.threshold);
      RenderOptions o = opts(m, 24, 20);
      o.ert = 0.004f;
      Frame ref = test::render(s, cam, o);
      for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (!isa_available(isa)) continue;
        o.isa = isa;
        Frame got = test::render(s, cam, o);
        EXPECT_LE(test::compare(got, ref).max, 1e-6) << "trial " << trial << " " << method_name(m) << " " << isa_name(isa);
        ++compared;
      }
      o.isa = Isa::scalar;
    }
  }
  if (compared == 0) GTEST_SKIP() << "no SIMD ISA on this machine";
}

// As d shrinks every method's image approaches the reference (RMSE over RGBA at d = 0.125 below
// that at d = 1, and small), on random scenes.
TEST(RandomDifferential, EveryMethodConvergesToTheReference) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    RandomScene rs = random_scene(rng);
    auto pv = prepare(rs.volume);
    Camera cam = orbit_camera(rs.orbit, rs.volume.bounding_radius());
    RenderOptions ro = opts(Method::reference, 24, 20, Isa::automatic);
    ro.reference_step = 1.0 / 64;
    Frame ref = test::render(make_scene(pv, rs.tf, Method::reference, 0.5, rs.threshold), cam, ro);
    for (Method m : kTableMethods) {
      double coarse = 0, fine = 0;
      for (double d : {1.0, 0.125}) {
        Frame f = test::render(make_scene(pv, rs.tf, m, d, rs.threshold), cam, opts(m, 24, 20, Isa::automatic));
        const double e = test::compare(f, ref).rmse;
        if (d == 1.0) coarse = e;
        if (d == 0.125) fine = e;
      }
      EXPECT_LT(fine, coarse) << "trial " << trial << " " << method_name(m);
      // preint's four-line alpha keeps an error at small x (up to 0.0026 per segment, README), so
      // it approaches the reference less closely than the methods with an exact or exp alpha.
      // Measured at d = 0.125 on these scenes: preint 0.007-0.015, the others 0.0004-0.009.
      EXPECT_LT(fine, m == Method::preint ? 0.02 : 0.01) << "trial " << trial << " " << method_name(m) << " coarse " << coarse;
    }
  }
}

}  // namespace
}  // namespace tauview
