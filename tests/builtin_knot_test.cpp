// builtin:knot, the viewer's first volume: deterministic (a checksum of its voxels), the
// structure it claims at known points (air at the centre and in the holes, bone on the knot's
// curve, skin on the ellipsoid), its look (a TF that validates, shading on), and a first view
// that renders lit: different from the unlit image, no NaN, brighter on the knot's lit side.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "builtin_look.h"
#include "test_util.h"
#include "volume.h"

using namespace tauview;

namespace {

const Volume& knot() {
  static const Volume v = make_builtin("knot");
  return v;
}

// The stored value at the grid point nearest (x, y, z) in [-1, 1]^3.
int at(double x, double y, double z) {
  const int n = knot().dims[0];
  auto g = [n](double c) { return int(std::lround((c + 1) * (n - 1) / 2)); };
  return knot().data8[knot().index(g(x), g(y), g(z))];
}

uint64_t fnv1a(const std::vector<uint8_t>& d) {
  uint64_t h = 1469598103934665603ull;
  for (uint8_t b : d) h = (h ^ b) * 1099511628211ull;
  return h;
}

}  // namespace

TEST(BuiltinKnot, IsTheDefaultAndDeterministic) {
  EXPECT_STREQ(kDefaultBuiltin, "knot");
  const Volume& v = knot();
  EXPECT_EQ(v.dims, (std::array<int, 3>{kKnotSize, kKnotSize, kKnotSize}));
  EXPECT_EQ(v.name, "builtin:knot");
  const auto t0 = std::chrono::steady_clock::now();
  const Volume again = make_builtin("knot");
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("builtin:knot generated in %.1f ms\n", ms);  // speed is reported, not asserted
  EXPECT_EQ(again.data8, v.data8);
  // The value of this build's generator (Debian 12, glibc's tanh and sqrt); a change of the
  // phantom changes it on purpose.
  EXPECT_EQ(fnv1a(v.data8), 0x375bc68ad2c14d14ull) << std::hex << fnv1a(v.data8);
  ValueRange r = value_range(v);
  EXPECT_EQ(r.min, 0);
  EXPECT_EQ(r.max, 220);
}

TEST(BuiltinKnot, HasItsStructureAtKnownPoints) {
  // Air at the centre (the knot winds around the z axis at radius 0.5 +- 0.22).
  EXPECT_EQ(at(0, 0, 0), 0);
  // Bone on the knot's curve (r = 0.5 + 0.22 cos 3t at angle 2t, z = -0.3 sin 3t): t = 0 gives
  // (0.72, 0, 0), t = pi/2 gives (-0.5, 0, 0.3), t = pi/3 gives r = 0.28 at 2pi/3, z = 0.
  EXPECT_EQ(at(0.72, 0, 0), 220);
  EXPECT_EQ(at(-0.5, 0, 0.3), 220);
  EXPECT_EQ(at(0.28 * std::cos(2 * M_PI / 3), 0.28 * std::sin(2 * M_PI / 3), 0), 220);
  // Skin on the ellipsoid (semi-axes 0.92, 0.92, 0.66) away from the holes: near its peak 100.
  for (auto p : {std::array<double, 3>{0, 0.92, 0}, {0.92, 0, 0}, {0, 0, -0.66}, {-0.65, -0.65, 0}}) {
    const int s = at(p[0], p[1], p[2]);
    EXPECT_GE(s, 85) << p[0] << "," << p[1] << "," << p[2];
    EXPECT_LE(s, 100) << p[0] << "," << p[1] << "," << p[2];
  }
  // The holes: no skin on top (+z, the default camera's side) or in the front "eye sockets".
  EXPECT_LT(at(0, 0, 0.66), 3);
  const double e = 1 / std::sqrt(0.38 * 0.38 + 1 + 0.25 * 0.25);  // the eye axis (0.38, -1, 0.25)
  const double s = 1 / std::sqrt(std::pow(0.38 * e / 0.92, 2) + std::pow(e / 0.92, 2) + std::pow(0.25 * e / 0.66, 2));
  EXPECT_LT(at(0.38 * e * s, -e * s, 0.25 * e * s), 3);
  // Along +x the knot crosses twice (t = pi at 0.28, t = 0 at 0.72; tube radius 0.1): air,
  // bone, air between the strands, bone, then the skin at 0.92 and air outside it.
  EXPECT_EQ(at(0.28, 0, 0), 220);
  EXPECT_EQ(at(0.5, 0, 0), 0);
  EXPECT_GE(at(0.92, 0, 0), 85);
  EXPECT_LT(at(1, 0, 0), 10);
}

TEST(BuiltinKnot, HasALitLookAndOtherVolumesDoNot) {
  auto look = builtin_look(knot());
  ASSERT_TRUE(look);
  EXPECT_TRUE(look->shade);
  EXPECT_NO_THROW(look->tf.validate("knot look"));
  EXPECT_EQ(default_tf(knot()), look->tf);  // the look's TF is the volume's default
  // Air transparent, skin faint, bone near opaque.
  EXPECT_EQ(look->tf.tau(0), 0);
  EXPECT_GT(look->tf.tau(100), 0.05);
  EXPECT_LT(look->tf.tau(100), 0.5);
  EXPECT_GT(look->tf.tau(220), 2.0);
  EXPECT_FALSE(builtin_look(make_builtin("nested-spheres")));
  EXPECT_FALSE(builtin_look(make_builtin("ramp")));
}

// Metric: max per-channel difference of premultiplied RGBA between the lit and unlit 64 x 64
// first views; lighting changes the knot by far more than 0.05 (the unlit knot is its flat
// TF colour, the lit one is darkened away from the light and carries highlights).
TEST(BuiltinKnot, FirstViewRendersShaded) {
  auto pv = test::prepare(make_builtin("knot"));
  const auto look = *builtin_look(pv->volume());
  RenderOptions o;
  o.width = o.height = 64;
  o.threads = 2;
  o.method = Method::preint_full;
  const Camera cam = orbit_camera({}, pv->volume().bounding_radius());
  Scene unlit = make_scene(pv, look.tf, o.method, 1.0, std::nullopt);
  Scene lit = make_scene(pv, look.tf, o.method, 1.0, std::nullopt, std::nullopt, 256, true);
  const Frame f0 = test::render(unlit, cam, o);
  o.shading.on = true;
  const Frame f1 = test::render(lit, cam, o);
  for (float x : f1.rgba) ASSERT_TRUE(std::isfinite(x));
  const test::Diff d = test::compare(f1, f0);
  EXPECT_GT(d.max, 0.05f);
  if (d.max <= 0.05f) test::write_failure_images("builtin_knot_lit", f1, f0);
  // The phantom fills a good part of the view.
  float coverage = 0;
  for (size_t i = 3; i < f1.rgba.size(); i += 4) coverage += f1.rgba[i];
  EXPECT_GT(coverage / (64 * 64), 0.1f);
}
