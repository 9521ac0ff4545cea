// Known answers of gradient lighting (lighting.h, kernel_shading.h): a linear ramp (one normal
// everywhere), the Lambert disc of an opaque sphere, a zero-gradient field, the first-moment
// weights of a segment, invariances (ESS, threads), and the interpolated lighting's RMSE
// against the shaded reference beside the constant one's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "error.h"
#include "kernel_shading.h"
#include "test_util.h"

namespace tauview {
namespace {

using test::compare;
using test::identical;
using test::kTableMethods;
using test::prepare;

const char* kTf = R"({"unit_distance": 1.0,
  "opacity": [[0, 0.0], [60, 0.0], [90, 0.25], [130, 0.05], [180, 0.3], [255, 0.6]],
  "color": [[0, 0.0, 0.0, 1.0], [90, 0.1, 0.4, 1.0], [130, 0.1, 0.9, 0.3], [180, 1.0, 0.9, 0.1], [255, 1.0, 0.2, 0.1]]})";

RenderOptions opts(Method m, int w = 40, int h = 40) {
  RenderOptions o = test::scalar_options(m, w, h);
  o.reference_step = 1.0 / 8;
  return o;
}

Shading lit(double ka = 0.1, double kd = 0.7, double ks = 0.2, double p = 10) {
  Shading s;
  s.on = true;
  s.ambient = ka, s.diffuse = kd, s.specular = ks, s.specular_power = p;
  return s;
}

// The kernels this CPU runs: scalar first, then every SIMD ISA (the known answers below hold
// for each).
std::vector<Isa> isas() {
  std::vector<Isa> v{Isa::scalar};
  for (Isa i : {Isa::sse4, Isa::avx2, Isa::avx512})
    if (isa_available(i)) v.push_back(i);
  return v;
}

// f = 40 + 3x + 2y + z on 24 x 20 x 18 voxels, anisotropic spacing.
Volume ramp_volume() {
  Volume v;
  v.dims = {24, 20, 18};
  v.spacing = {1.0, 1.5, 0.8};
  v.data8.resize(v.voxel_count());
  for (int z = 0; z < v.dims[2]; ++z)
    for (int y = 0; y < v.dims[1]; ++y)
      for (int x = 0; x < v.dims[0]; ++x) v.data8[v.index(x, y, z)] = uint8_t(40 + 3 * x + 2 * y + z);
  v.name = "ramp3";
  return v;
}

// {D, S} of normal n (unit) under the light of cam.
void expected_light(const Shading& sh, const Camera& cam, Vec3 n, double& D, double& S) {
  const LightSetup L = make_light_setup(sh, cam);
  const Vec3 l{L.l[0], L.l[1], L.l[2]}, h{L.h[0], L.h[1], L.h[2]};
  D = sh.ambient + sh.diffuse * std::abs(dot(n, l));
  S = sh.specular * std::pow(std::abs(dot(n, h)), sh.specular_power);
}

// [SECTION] Linear ramp: one normal, so shaded = D x unlit colour + S x unlit opacity

TEST(ShadingRamp, EveryMethodIsDTimesColourPlusSTimesOpacity) {
  const Volume v = ramp_volume();
  auto pv = prepare(v);
  const TransferFunction tf = parse_tf(kTf, "tf");
  // The exact normal (world units: a / spacing) and the one the volume stores: the gradient in
  // voxel units (3, 2, 1) times k = 2, exactly (faces included: a linear field's one-sided
  // differences are exact), over the spacing in the kernel.
  const Vec3 g{3.0 / 1.0, 2.0 / 1.5, 1.0 / 0.8};
  const Vec3 n = normalize(g);
  EXPECT_EQ(pv->gradient_scale(), 2.0);
  const Vec3 nq = normalize(Vec3{6.0 / 1.0, 4.0 / 1.5, 2.0 / 0.8});
  EXPECT_GT(dot(n, nq), 0.9999);
  for (bool head : {true, false}) {
    Shading sh = lit();
    if (!head) sh.headlight = false, sh.light_azimuth = -40, sh.light_elevation = 25;
    OrbitParams op;
    op.azimuth_deg = 35, op.elevation_deg = 20;
    const Camera cam = orbit_camera(op, v.bounding_radius());
    for (Isa isa : isas())
      for (Method m : kAllMethods) {
        if (m == Method::reference && isa != Isa::scalar) continue;
        for (double d : {0.5, 0.9}) {
          Scene s = make_scene(pv, tf, m, d, std::nullopt, std::nullopt, 256, true);
          RenderOptions o = opts(m, 24, 24);
          o.isa = isa;
          const Frame unlit = test::render(s, cam, o);
          o.shading = sh;
          const Frame shaded = test::render(s, cam, o);
          double D, S;
          expected_light(sh, cam, m == Method::reference ? n : nq, D, S);
          float worst = 0, top = 0;
          for (size_t i = 0; i < unlit.rgba.size(); i += 4) {
            for (int ch = 0; ch < 3; ++ch) {
              const double want = D * unlit.rgba[i + ch] + S * unlit.rgba[i + 3];
              worst = std::max(worst, float(std::abs(shaded.rgba[i + ch] - want)));
            }
            worst = std::max(worst, std::abs(shaded.rgba[i + 3] - unlit.rgba[i + 3]));
            top = std::max(top, unlit.rgba[i + 3]);
          }
          EXPECT_GT(top, 0.3f) << method_name(m);
          // Float rounding only (the stored normal is the same at every voxel).
          EXPECT_LT(worst, 2e-5f) << isa_name(isa) << " " << method_name(m) << " d " << d
                                  << (head ? " headlight" : " fixed light");
        }
      }
  }
}

// [SECTION] Lambert disc: f = |x - c|^2, an opaque shell under an orthographic headlight

Volume sphere_field(int n) {
  // 4 |x - c|^2 with c at the centre (half-integer): whole numbers, central differences exact.
  Volume v;
  v.dims = {n, n, n};
  v.is16 = true;
  v.source_type = SampleType::u16;
  v.data16.resize(v.voxel_count());
  const double c = 0.5 * (n - 1);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        v.data16[v.index(x, y, z)] = uint16_t(4 * ((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c)));
  v.name = "sphere-field";
  return v;
}

TEST(ShadingSphere, OpaqueShellIsALambertDisc) {
  const int n = 40;
  const double R = 14, f0 = 4 * R * R;
  auto pv = prepare(sphere_field(n));
  TransferFunction tf;  // opaque beyond the iso-surface f = f0: the inside of the sphere is empty
  tf.opacity = {{0, 0.99999}, {f0 - 1, 0.99999}, {f0, 0.0}, {65535, 0.0}};
  tf.color = {{0, 0.8, 0.6, 0.4}, {65535, 0.8, 0.6, 0.4}};
  const double col[3] = {0.8, 0.6, 0.4};
  OrbitParams op;
  op.ortho = true;
  const Camera cam = orbit_camera(op, pv->volume().bounding_radius());
  const Shading sh = lit();
  const int W = 64;
  for (Isa isa : isas())
    for (bool cell : {false, true})
      for (Method m : kAllMethods) {
        if (m == Method::reference && isa != Isa::scalar) continue;
        // The field rises outwards: the ball inside R is opaque. The window keeps the TF's edge
        // within one table entry (8 data units, 0.07 voxels at R).
        Scene s = make_scene(pv, tf, m, 0.25, std::nullopt, DataWindow{0, 2047}, 256, true);
        RenderOptions o = opts(m, W, W);
        o.isa = isa;
        const Frame unlit = test::render(s, cam, o);
        o.shading = sh;
        if (cell) o.gradient_budget = 0;
        if (cell && m == Method::reference) continue;
        const Frame f = test::render(s, cam, o);
        // Pixel centre -> world: the ortho view spans 2 * bounding radius.
        const double half = pv->volume().bounding_radius();
        float worst = 0;
        int counted = 0;
        for (int py = 0; py < W; ++py)
          for (int px = 0; px < W; ++px) {
            const double x = ((px + 0.5) / W * 2 - 1) * half, y = (1 - (py + 0.5) / W * 2) * half;
            const double r2 = x * x + y * y;
            if (r2 > 0.64 * R * R) continue;
            const float* p = f.pixel(px, py);
            const float* u = unlit.pixel(px, py);
            if (p[3] < 0.999f) continue;
            const double cosv = std::sqrt(1 - r2 / (R * R));
            const double D = sh.ambient + sh.diffuse * cosv, S = sh.specular * std::pow(cosv, sh.specular_power);
            // The 1D methods' unlit colour lacks self-attenuation (too bright for an opaque
            // segment), so the disc is D times their unlit colour; the others' unlit colour is c.
            for (int ch = 0; ch < 3; ++ch) {
              worst = std::max(worst, float(std::abs(p[ch] - (u[ch] * D + S * u[3]))));
              if (m == Method::standard || m == Method::preint_full || m == Method::reference)
                worst = std::max(worst, float(std::abs(p[ch] - (col[ch] * D + S))));
            }
            ++counted;
          }
        EXPECT_GT(counted, 250) << method_name(m);
        // Precomputed: the surface is met up to a sample (d = 0.25) inside R; the cell gradient of
        // a quadratic is off by up to half a voxel along each axis.
        EXPECT_LT(worst, cell ? 0.05f : 0.02f) << isa_name(isa) << " " << method_name(m)
                                                << (cell ? " cell gradients" : "");
      }
}

// [SECTION] Magnitude-weighted gradients: the raw central differences are interpolated

// f = a(x) + b(x) y on 10 x 8 x 6 voxels, constant along z. Voxel column x = 4 has the gradient
// (63.5, 0, 0) per voxel, its neighbour x = 5 has (0, 2, 0): between them the interpolated
// gradient (1 - t) (63.5, 0, 0) + t (0, 2, 0) points along x until t is close to 1, while
// interpolated unit normals would turn by 45 degrees at t = 0.5. Every central difference is a
// multiple of 0.5 and the largest is 63.5, so the stored gradients are exactly 2 g (8-bit) or
// 2 j g (16-bit: j = 258). With spacing, the world gradient is g / spacing.
Volume two_gradient_volume(bool is16, Vec3 spacing) {
  const int a[10] = {60, 60, 60, 60, 120, 187, 120, 120, 120, 120};
  const int b[10] = {2, 2, 2, 2, 0, 2, 0, 0, 0, 0};
  Volume v;
  v.dims = {10, 8, 6};
  v.spacing = spacing;
  v.is16 = is16;
  v.source_type = is16 ? SampleType::u16 : SampleType::u8;
  if (is16) v.data16.resize(v.voxel_count());
  else v.data8.resize(v.voxel_count());
  for (int z = 0; z < v.dims[2]; ++z)
    for (int y = 0; y < v.dims[1]; ++y)
      for (int x = 0; x < v.dims[0]; ++x) {
        const int f = a[x] + b[x] * y;
        if (is16) v.data16[v.index(x, y, z)] = uint16_t(f);
        else v.data8[v.index(x, y, z)] = uint8_t(f);
      }
  v.name = "two-gradients";
  return v;
}

// The central difference (one-sided on the faces) of v at voxel (x, y, z) in world units, in
// double.
Vec3 central_difference(const Volume& v, int x, int y, int z) {
  double g[3];
  const int p[3] = {x, y, z};
  for (int ax = 0; ax < 3; ++ax) {
    int lo[3] = {x, y, z}, hi[3] = {x, y, z};
    if (p[ax] > 0) --lo[ax];
    if (p[ax] + 1 < v.dims[size_t(ax)]) ++hi[ax];
    g[ax] = (v.value(v.index(hi[0], hi[1], hi[2])) - v.value(v.index(lo[0], lo[1], lo[2]))) / (hi[ax] - lo[ax]) /
            v.spacing[ax];
  }
  return {g[0], g[1], g[2]};
}

// An orthographic view down -z through the volume, each ray at one (x, y): every sample of a
// ray has the same gradient, so each pixel is D x unlit colour + S x unlit opacity with {D, S} of
// the bilinear interpolation of the four columns' central differences around (x, y) (or of their
// unit normals, which this must not match). 8-bit isotropic, and 16-bit with x spacing 0.5.
TEST(ShadingGradients, TheInterpolatedGradientIsWeightedByTheCornersMagnitudes) {
  for (bool is16 : {false, true}) {
    const Volume v = two_gradient_volume(is16, is16 ? Vec3{0.5, 1, 1} : Vec3{1, 1, 1});
    auto pv = prepare(v);
    EXPECT_EQ(pv->gradient_scale(), is16 ? 516.0 : 2.0);
    const TransferFunction tf = test::constant_tf(0.15, 0.9, 0.6, 0.3);
    Shading sh = lit();
    sh.headlight = false, sh.light_azimuth = 90, sh.light_elevation = 80;  // nearly along +y
    OrbitParams op;
    op.ortho = true;
    const Camera cam = orbit_camera(op, v.bounding_radius());
    const int W = 96;
    const double half = v.bounding_radius();
    for (Isa isa : isas())
      for (Method m : kAllMethods) {
        if (m == Method::reference && isa != Isa::scalar) continue;
        Scene s = make_scene(pv, tf, m, 0.5, std::nullopt, std::nullopt, 256, true);
        RenderOptions o = opts(m, W, W);
        o.isa = isa;
        const Frame unlit = test::render(s, cam, o);
        o.shading = sh;
        const Frame shaded = test::render(s, cam, o);
        float worst = 0, worst_unit = 0;
        int counted = 0;
        for (int py = 0; py < W; ++py)
          for (int px = 0; px < W; ++px) {
            // Pixel centre -> voxel coordinates (the box is centred on the origin).
            const double x = ((px + 0.5) / W * 2 - 1) * half / v.spacing.x + 4.5;
            const double y = (1 - (py + 0.5) / W * 2) * half + 3.5;
            if (x < 0.25 || x > 8.75 || y < 0.25 || y > 6.75) continue;
            const int ix = std::min(int(x), 8), iy = std::min(int(y), 6);
            const double fx = x - ix, fy = y - iy;
            Vec3 g{0, 0, 0}, u{0, 0, 0};
            for (int k = 0; k < 4; ++k) {
              const Vec3 gc = central_difference(v, ix + (k & 1), iy + (k >> 1), 0);
              const double w = ((k & 1) ? fx : 1 - fx) * ((k & 2) ? fy : 1 - fy);
              g = g + gc * w;
              if (length(gc) > 0) u = u + normalize(gc) * w;
            }
            double D = sh.ambient, S = 0, Du = sh.ambient, Su = 0;
            if (length(g) > 0) expected_light(sh, cam, normalize(g), D, S);
            if (length(u) > 0) expected_light(sh, cam, normalize(u), Du, Su);
            const float* p = shaded.pixel(px, py);
            const float* q = unlit.pixel(px, py);
            for (int ch = 0; ch < 3; ++ch) {
              worst = std::max(worst, float(std::abs(p[ch] - (D * q[ch] + S * q[3]))));
              worst_unit = std::max(worst_unit, float(std::abs(p[ch] - (Du * q[ch] + Su * q[3]))));
            }
            ++counted;
          }
        const std::string name = std::string(isa_name(isa)) + " " + method_name(m) + (is16 ? " 16-bit" : "");
        EXPECT_GT(counted, is16 ? 1000 : 2000) << name;
        // Float rounding of the ray positions and the interpolation.
        EXPECT_LT(worst, 1e-4f) << name;
        // Unit normals, interpolated, are far off between the two columns.
        EXPECT_GT(worst_unit, 0.1f) << name;
      }
  }
}

// [SECTION] Zero gradient: ambient only, no NaN

// A constant 17^3 volume (zero gradient everywhere) with a constant TF, seen obliquely.
struct ConstantScene {
  std::shared_ptr<const PreparedVolume> pv = prepare(make_constant({17, 17, 17}, 120));
  TransferFunction tf = test::constant_tf(0.2, 0.9, 0.5, 0.3);
  Camera cam = orbit_camera(OrbitParams{.azimuth_deg = 20}, pv->volume().bounding_radius());

  // fn(scene, options, name) for every ISA, method and gradient source (precomputed, cell) on a
  // 16x16 image at d = 0.7; the options come unlit, with the ISA and the gradient budget set.
  template <class Fn>
  void for_each_case(Fn fn) const {
    for (Isa isa : isas())
      for (bool cell : {false, true})
        for (Method m : kAllMethods) {
          if (m == Method::reference && isa != Isa::scalar) continue;
          const Scene s = make_scene(pv, tf, m, 0.7, std::nullopt, std::nullopt, 256, true);
          RenderOptions o = opts(m, 16, 16);
          o.isa = isa;
          if (cell) o.gradient_budget = 0;
          fn(s, o, std::string(isa_name(isa)) + " " + method_name(m) + (cell ? " cell gradients" : ""));
        }
  }
};

TEST(ShadingZeroGradient, AmbientOnly) {
  const ConstantScene c;
  c.for_each_case([&](const Scene& s, RenderOptions o, const std::string& name) {
    const Frame unlit = test::render(s, c.cam, o);
    o.shading = lit(0.3);
    const Frame shaded = test::render(s, c.cam, o);
    float worst = 0;
    for (size_t i = 0; i < unlit.rgba.size(); ++i) {
      ASSERT_TRUE(std::isfinite(shaded.rgba[i])) << name;
      const float want = i % 4 == 3 ? unlit.rgba[i] : 0.3f * unlit.rgba[i];
      worst = std::max(worst, std::abs(shaded.rgba[i] - want));
    }
    EXPECT_LT(worst, 1e-6f) << name;
  });
}

// [SECTION] Gradient opacity: a known factor on the ramp, transparency where the gradient is zero

TEST(ShadingGradientOpacity, RampScalesTheExtinctionByTheKnownFactor) {
  // The ramp's gradient magnitude is |a| = |(3/1, 2/1.5, 1/0.8)| everywhere (one-sided
  // differences on the faces are exact too), so f = (|a| - lo) / (hi - lo) at every sample, and
  // the image is that of the TF whose extinction is f tau (tau interpolates linearly, so
  // scaling the control points' tau scales all of it). One colour, so preint-full's scaled
  // table lookup is exact as well.
  const Volume v = ramp_volume();
  auto pv = prepare(v);
  const double mag = std::sqrt(9.0 + (2 / 1.5) * (2 / 1.5) + (1 / 0.8) * (1 / 0.8));
  const double lo = 2, hi = 5, f = (mag - lo) / (hi - lo);
  TransferFunction tf;
  tf.opacity = {{0, 0.0}, {60, 0.0}, {90, 0.3}, {130, 0.1}, {255, 0.5}};
  tf.color = {{0, 0.9, 0.6, 0.3}, {255, 0.9, 0.6, 0.3}};
  TransferFunction scaled = tf;
  for (auto& p : scaled.opacity)
    p.a = opacity_from_tau(f * tau_from_opacity(p.a, tf.unit_distance), tf.unit_distance);
  OrbitParams op;
  op.azimuth_deg = 35, op.elevation_deg = 20;
  const Camera cam = orbit_camera(op, v.bounding_radius());
  for (Isa isa : isas())
    for (Method m : kAllMethods)
      for (double d : {0.5, 0.9}) {
        if (m == Method::reference && isa != Isa::scalar) continue;
        RenderOptions o = opts(m, 24, 24);
        o.isa = isa;
        o.shading = lit();
        const Frame want = test::render(make_scene(pv, scaled, m, d, std::nullopt, std::nullopt, 256, true), cam, o);
        o.shading.gradient_opacity = true, o.shading.gradient_lo = lo, o.shading.gradient_hi = hi;
        Scene s = make_scene(pv, tf, m, d, std::nullopt, std::nullopt, 256, true);
        const Frame got = test::render(s, cam, o);
        o.shading.gradient_opacity = false;
        const Frame off = test::render(s, cam, o);
        // Float rounding of the tables and of 1 - (1 - alpha)^f; the factor itself moves the
        // image by far more.
        EXPECT_LT(compare(got, want).max, 2e-4f) << isa_name(isa) << " " << method_name(m) << " d " << d;
        EXPECT_GT(compare(off, want).max, 0.02f) << isa_name(isa) << " " << method_name(m) << " d " << d;
      }
}

TEST(ShadingGradientOpacity, ZeroGradientIsTransparentWhenLoIsPositive) {
  const ConstantScene c;
  c.for_each_case([&](const Scene& s, RenderOptions o, const std::string& name) {
    o.shading = lit();
    EXPECT_GT(test::render(s, c.cam, o).rgba[(8 * 16 + 8) * 4 + 3], 0.5f) << name;
    o.shading.gradient_opacity = true, o.shading.gradient_lo = 0.5, o.shading.gradient_hi = 1;
    const Frame f = test::render(s, c.cam, o);
    for (float x : f.rgba) ASSERT_EQ(x, 0.0f) << name;
  });
}

TEST(ShadingGradientOpacity, ParseAndValidate) {
  Shading s;
  parse_gradient_opacity("10,200", s);
  EXPECT_TRUE(s.gradient_opacity);
  EXPECT_EQ(s.gradient_lo, 10);
  EXPECT_EQ(s.gradient_hi, 200);
  EXPECT_EQ(gradient_opacity_name(s), "10,200");
  parse_gradient_opacity("off", s);
  EXPECT_FALSE(s.gradient_opacity);
  for (const char* bad : {"5,5", "6,5", "-1,5", "1", "1,2,3", "a,b", "1,inf"})
    EXPECT_THROW(parse_gradient_opacity(bad, s), Error) << bad;
  s.gradient_opacity = true, s.gradient_lo = 3, s.gradient_hi = 1;
  EXPECT_THROW(validate(s), Error);
}

// [SECTION] The first-moment weights

TEST(ShadingMoments, WeightOfAStepTf) {
  // Zero opacity below 100, constant above: a segment from 50 to 150 emits on [100, 150] only,
  // so its back sample's weight is 0.75 (and the front's, from 150 to 50, 0.25).
  TransferFunction tf;
  tf.opacity = {{0, 0}, {100, 0}, {100.0001, 0.3}, {255, 0.3}};
  tf.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  BakeParams p;
  p.size = 256, p.step = 1.0, p.moments = true;
  BakedTables t = bake(tf, p);
  bake_moments(tf, p, t);
  for (auto [sf, sb, w] : {std::tuple{50.0f, 150.0f, 0.75f}, {150.0f, 50.0f, 0.25f}, {120.0f, 200.0f, 0.5f}}) {
    const Rgba A = preint_average(t.summed.data(), t.size, std::min(sf, sb), std::max(sf, sb));
    float B[4];
    preint_moment(t, sf, sb, A, B);
    EXPECT_NEAR(B[3] / A.a, w, 2e-3) << sf << " -> " << sb;
    EXPECT_NEAR(B[0] / A.r, w, 2e-3);
  }
  // Equal ends (and ends closer than kMinMomentDelta): the limit 1/2, finite.
  const Rgba A = preint_average(t.summed.data(), t.size, 180, 180);
  float B[4];
  preint_moment(t, 180, 180, A, B);
  EXPECT_FLOAT_EQ(B[3], 0.5f * A.a);
}

TEST(ShadingMoments, MagnitudeRatioMapsTheWeightToTheNormalsParameter) {
  // t(w) = w |g_b| / ((1 - w) |g_f| + w |g_b|) = r w, here with w = 0.25 (a = 2, ab = 0.5).
  EXPECT_FLOAT_EQ(magnitude_ratio(2, 0.5f, 3, 3), 1.0f);          // equal magnitudes: Lum's w
  EXPECT_FLOAT_EQ(0.25f * magnitude_ratio(2, 0.5f, 1, 3), 0.5f);  // 0.25 * 3 / (0.75 + 0.75)
  EXPECT_FLOAT_EQ(0.25f * magnitude_ratio(2, 0.5f, 3, 1), 0.1f);  // 0.25 * 1 / (2.25 + 0.25)
  EXPECT_FLOAT_EQ(0.25f * magnitude_ratio(2, 0.5f, 1e-3f, 5), 0.25f * 5 / (0.75f * 1e-3f + 1.25f));
  // An end without gradient (a plateau) keeps Lum's weight; no weight: finite.
  EXPECT_FLOAT_EQ(magnitude_ratio(2, 0.5f, 0, 5), 1.0f);
  EXPECT_FLOAT_EQ(magnitude_ratio(2, 0.5f, 5, 0), 1.0f);
  EXPECT_FLOAT_EQ(magnitude_ratio(2, 0.5f, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(magnitude_ratio(0, 0, 1, 3), 1.0f);
}

// [SECTION] Invariances: ESS on/off and 1 vs N threads bit-identical

TEST(ShadingInvariance, EssAndThreadsIdentical) {
  auto pv = test::spheres();
  const TransferFunction tf = parse_tf(kTf, "tf");
  OrbitParams op;
  op.azimuth_deg = 30, op.elevation_deg = 15;
  const Camera cam = orbit_camera(op, pv->volume().bounding_radius());
  for (Method m : kTableMethods)
    for (auto seg : {SegmentLighting::interpolated, SegmentLighting::constant}) {
      Scene s = make_scene(pv, tf, m, 0.9, 70.0, std::nullopt, 256, true);
      RenderOptions o = opts(m, 48, 48);
      o.shading = lit();
      o.shading.segments = seg;
      o.ert = 0.004f;
      const Frame a = test::render(s, cam, o);
      o.ess = false;
      const Frame b = test::render(s, cam, o);
      o.ess = true, o.threads = 0;
      const Frame c = test::render(s, cam, o);
      EXPECT_TRUE(identical(a, b)) << method_name(m) << " ESS";
      EXPECT_TRUE(identical(a, c)) << method_name(m) << " threads";
    }
}

// [SECTION] A semi-transparent shell: RMSE against the shaded reference

TEST(ShadingShell, InterpolatedAgainstConstantLighting) {
  auto pv = prepare(make_builtin("nested-spheres"));
  TransferFunction tf;  // a thin semi-transparent shell
  tf.opacity = {{0, 0}, {100, 0}, {128, 0.5}, {156, 0}, {255, 0}};
  tf.color = {{0, 1, 0.8, 0.5}, {255, 1, 0.8, 0.5}};
  OrbitParams op;
  op.azimuth_deg = 25, op.elevation_deg = 10;
  const Camera cam = orbit_camera(op, pv->volume().bounding_radius());
  Shading sh = lit();
  sh.headlight = false, sh.light_azimuth = 60, sh.light_elevation = 30;
  Scene rs = make_scene(pv, tf, Method::reference, 1.0, std::nullopt);
  RenderOptions ro = opts(Method::reference, 64, 64);
  ro.shading = sh;
  ro.threads = 0;
  const Frame ref = test::render(rs, cam, ro);
  for (Method m : {Method::preint_exact, Method::preint, Method::preint_simple, Method::preint_full}) {
    std::printf("%-13s %5s %12s %12s\n", method_name(m), "d", "interpolated", "constant");
    for (double d : {0.25, 0.5, 0.75, 1.0, 1.5, 2.0}) {
      Scene s = make_scene(pv, tf, m, d, std::nullopt, std::nullopt, 256, true);
      RenderOptions o = opts(m, 64, 64);
      o.shading = sh;
      o.threads = 0;
      const double e_int = compare(test::render(s, cam, o), ref).rmse;
      o.shading.segments = SegmentLighting::constant;
      const double e_const = compare(test::render(s, cam, o), ref).rmse;
      std::printf("%-13s %5.2f %12.5f %12.5f\n", "", d, e_int, e_const);
      // The issue's known answer. Lum's weights with t = x (before the magnitude ratio r of
      // kernel_shading.h) lost at d = 0.5 and 0.75 on every method here (preint-full 0.00233
      // against 0.00195) and won at d = 1.
      // One exception, `preint` (the paper's method) at d = 0.25: 0.00325 against 0.00322. Its
      // colour has no self-attenuation, so its images are too bright (mean error +0.0011 unlit),
      // and there the constant lighting, the darker of the two, wins by cancelling that bias:
      // against the exact lighting of the same segments (docs/lighting.md) the interpolated
      // one is 2.6x closer (0.00048 against 0.00126). 2% is allowed for it there only.
      const double slack = m == Method::preint && d == 0.25 ? 1.02 : 1.0;
      EXPECT_LE(e_int, e_const * slack) << method_name(m) << " d " << d;
    }
  }
}

}  // namespace
}  // namespace tauview

namespace tauview {
namespace {

// [SECTION] SIMD kernels against the scalar shaded loop (every ISA this CPU runs)
//
// Metric: max per-channel absolute difference. The issue allows 1/255; the kernels perform the
// scalar loop's float operations in its order (as the unshaded ones), so 1e-6 is asserted.

// `o` (scalar) against the same options on `isa`: within 1e-6 per channel, and bit-identical
// with ESS on and off (failure images written under `name`). Returns the ISA's frame.
Frame expect_isa_matches_scalar(const Scene& s, const Camera& cam, RenderOptions o, Isa isa, const std::string& name) {
  const Frame want = test::render(s, cam, o);
  o.isa = isa;
  const Frame got = test::render(s, cam, o);
  o.ess = false;
  const Frame got_no_ess = test::render(s, cam, o);
  const float diff = compare(got, want).max;
  if (diff > 1e-6f) test::write_failure_images("shading_" + name, got, want);
  EXPECT_LE(diff, 1e-6f) << name;
  EXPECT_TRUE(identical(got, got_no_ess)) << name << " ESS on/off";
  return got;
}

TEST(ShadingSimd, EveryIsaMatchesScalar) {
  const auto ml = prepare(make_builtin("marschner-lobb"));
  const auto ml16 = prepare(test::to_u16(make_builtin("marschner-lobb"), 5, 13));
  const auto spheres = test::spheres();
  const TransferFunction tf = parse_tf(kTf, "tf");
  int tested = 0;
  for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512}) {
    if (!isa_available(isa)) continue;
    for (Method m : kTableMethods)
      for (int vol = 0; vol < 3; ++vol) {
        const auto& pv = vol == 0 ? ml : vol == 1 ? ml16 : spheres;
        OrbitParams op;
        op.azimuth_deg = 20 + 15 * vol, op.elevation_deg = 10, op.ortho = vol == 1;
        const Camera cam = orbit_camera(op, pv->volume().bounding_radius());
        for (auto seg : {SegmentLighting::interpolated, SegmentLighting::constant}) {
          const double d = vol == 2 ? 0.9 : 0.45;
          const int size = vol == 1 && m != Method::preint_full ? 1024 : 256;
          Scene s = make_scene(pv, tf, m, d, vol == 2 ? std::optional<double>(70.0) : std::nullopt, std::nullopt,
                               size, true);
          RenderOptions o = opts(m, 37, 29);
          o.ert = vol == 2 ? 0.004f : 0.0f;
          o.shading = lit();
          o.shading.segments = seg;
          if (vol == 1) o.shading.headlight = false, o.shading.light_azimuth = 120, o.shading.light_elevation = -20;
          expect_isa_matches_scalar(s, cam, o, isa,
                                    std::string(isa_name(isa)) + "_" + method_name(m) + "_" + std::to_string(vol) +
                                        (seg == SegmentLighting::constant ? "_constant" : ""));
          ++tested;
        }
      }
  }
  if (!tested) GTEST_SKIP() << "no SIMD kernel on this CPU";
}

// Gradient opacity (over the precomputed magnitudes and over the cell gradient's own) and the
// cell-gradient fallback, forced on these small volumes by a zero gradient budget, on plain and
// redundant samples of 8 and 16 bits. Same metric and bound as above.
TEST(ShadingSimd, GradientOpacityAndCellGradientsMatchScalar) {
  const auto ml = prepare(make_builtin("marschner-lobb"));
  const auto ml16 = prepare(test::to_u16(make_builtin("marschner-lobb"), 5, 13));
  const TransferFunction tf = parse_tf(kTf, "tf");
  enum Variant { go, cell_plain, cell_redundant, cell_go, kVariants };
  const char* names[] = {"go", "cell_plain", "cell_redundant", "cell_go"};
  int tested = 0;
  for (Isa isa : isas()) {
    if (isa == Isa::scalar) continue;
    for (Method m : kTableMethods)
      for (int vol = 0; vol < 2; ++vol)
        for (int v = 0; v < kVariants; ++v) {
          const auto& pv = vol == 0 ? ml : ml16;
          OrbitParams op;
          op.azimuth_deg = 25 + 20 * vol, op.elevation_deg = 15, op.ortho = vol == 1;
          const Camera cam = orbit_camera(op, pv->volume().bounding_radius());
          Scene s = make_scene(pv, tf, m, vol == 0 ? 0.45 : 0.9, vol == 1 ? std::optional<double>(70.0) : std::nullopt,
                               std::nullopt, 256, true);
          RenderOptions o = opts(m, 37, 29);
          o.ert = vol == 1 ? 0.004f : 0.0f;
          o.shading = lit();
          // The constant segment lighting once, with both gradient opacity and cell gradients.
          if (v == cell_go) o.shading.segments = SegmentLighting::constant;
          if (v == go || v == cell_go) {
            // A range inside the volume's magnitudes, so f takes every value in [0, 1].
            const double top = pv->gradient_magnitude_max();
            o.shading.gradient_opacity = true, o.shading.gradient_lo = 0.1 * top, o.shading.gradient_hi = 0.5 * top;
          }
          if (v != go) o.gradient_budget = 0;
          if (v == cell_redundant) o.layout = Layout::redundant;
          const std::string name = std::string(isa_name(isa)) + "_" + method_name(m) + "_" + std::to_string(vol) +
                                   "_" + names[v];
          const Frame got = expect_isa_matches_scalar(s, cam, o, isa, name);
          if (v == go || v == cell_go) {  // the factor matters: the image without it differs
            o.shading.gradient_opacity = false;
            EXPECT_GT(compare(test::render(s, cam, o), got).max, 0.01f) << name;
          }
          ++tested;
        }
  }
  if (!tested) GTEST_SKIP() << "no SIMD kernel on this CPU";
}

}  // namespace
}  // namespace tauview
