// Distributed rendering of pieces (RenderOptions::piece): a volume cut into pieces along one
// plane, each piece rendered on its own (samples fixed by the whole box, segments by the
// piece's half-open box) and composited front to back, equals the whole volume's image, for
// every method, ISA path, ESS on and off, perspective and ortho.
#include <gtest/gtest.h>

#include <limits>

#include "render.h"
#include "test_util.h"

namespace tauview {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Voxels [x0, x1] of v along x (both ends included), as a volume of its own.
Volume slab_x(const Volume& v, int x0, int x1) {
  Volume p;
  p.dims = {x1 - x0 + 1, v.dims[1], v.dims[2]};
  p.spacing = v.spacing, p.is16 = v.is16, p.value_scale = v.value_scale, p.value_offset = v.value_offset;
  if (v.is16) p.data16.resize(p.voxel_count());
  else p.data8.resize(p.voxel_count());
  for (int z = 0; z < v.dims[2]; ++z)
    for (int y = 0; y < v.dims[1]; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (v.is16) p.data16[p.index(x - x0, y, z)] = v.data16[v.index(x, y, z)];
        else p.data8[p.index(x - x0, y, z)] = v.data8[v.index(x, y, z)];
      }
  return p;
}

struct PieceImage {
  Frame frame;
  double centre_x;  // the piece's own box centre, world x of the whole volume
};

// The whole volume split at voxel plane `cut` into [0, cut] and [cut, n-1] (sharing that plane,
// as VTK's extents do), each padded by `ghost` planes of its neighbour's data.
std::vector<PieceImage> render_pieces(const Volume& v, int cut, int ghost, const TransferFunction& tf, Method m,
                                      double d, const Camera& cam, RenderOptions o) {
  const Vec3 ext = v.extent();
  const Vec3 lo = ext * -0.5, hi = ext * 0.5;
  const double plane = lo.x + cut * v.spacing.x;
  std::vector<PieceImage> out;
  for (int side = 0; side < 2; ++side) {
    const int d0 = side == 0 ? 0 : std::max(0, cut - ghost);
    const int d1 = side == 0 ? std::min(v.dims[0] - 1, cut + ghost) : v.dims[0] - 1;
    Volume p = slab_x(v, d0, d1);
    // The piece's data box in the whole frame, and the shift that centres it.
    const double data_lo = lo.x + d0 * v.spacing.x, data_hi = lo.x + d1 * v.spacing.x;
    const Vec3 shift{0.5 * (data_lo + data_hi), 0, 0};
    RenderOptions::Piece pc;
    pc.whole_lo = lo - shift, pc.whole_hi = hi - shift;
    pc.own_lo = Vec3{side == 0 ? -kInf : plane, -kInf, -kInf} - shift;
    pc.own_hi = Vec3{side == 0 ? plane : kInf, kInf, kInf} - shift;
    o.piece = pc;
    Camera c = cam;
    c.position = c.position - shift;
    Scene s = make_scene(test::prepare(std::move(p)), tf, m, d, 32.0, default_window(v), 256, o.shading.on);
    out.push_back({test::render(s, c, o), shift.x});
  }
  return out;
}

// Front to back over premultiplied RGBA: the piece nearer the camera (along x, as a slab) first.
Frame composite_front_to_back(const Frame& front, const Frame& back) {
  Frame f = front;
  for (size_t i = 0; i < f.rgba.size(); i += 4) {
    const float t = 1.0f - front.rgba[i + 3];
    for (int k = 0; k < 4; ++k) f.rgba[i + k] = front.rgba[i + k] + t * back.rgba[i + k];
  }
  return f;
}

Camera oblique(double radius, bool ortho) {
  OrbitParams p;
  p.azimuth_deg = 62, p.elevation_deg = 24, p.ortho = ortho;  // most rays cross the plane x = cut
  return orbit_camera(p, radius);
}

// Both pieces sample the whole ray's positions, but each computes them in its own frame (float
// voxel coordinates offset by the piece's shift): positions differ by ~1e-5 voxel, pixels by
// ~1e-5. A sample within that distance of the cut plane may be owned by both pieces or neither
// (one segment counted twice or dropped in a rare pixel): hence the max.
// The spheres' default TF until 2026-12-18 (before the default took Otsu's split), which these
// tolerances were measured with: a ramp from just above 0 to the maximum, 252.
TransferFunction spheres_tf() {
  const double s0 = 1.96875, s1 = 252, span = s1 - s0;
  TransferFunction tf;
  tf.opacity = {{0, 0.0}, {s0, 0.0}, {s0 + 0.15 * span, 0.04}, {s0 + 0.5 * span, 0.15}, {s1, 0.5}};
  tf.color = {{s0, 0.23, 0.30, 0.75}, {s0 + 0.3 * span, 0.55, 0.75, 0.95}, {s0 + 0.6 * span, 0.96, 0.80, 0.45},
              {s1, 0.85, 0.20, 0.15}};
  return tf;
}
constexpr double kRmse = 2e-4, kMax = 0.03;
// `reference` is no sampling of fixed positions: its midpoint sub-steps (1/8 voxel here) restart
// at the cut, an O(h^2) change of its quadrature.
constexpr double kReferenceRmse = 1e-3;

TEST(Pieces, TwoHalvesCompositedEqualTheWholeVolumeForEveryMethod) {
  const Volume& v = test::spheres()->volume();
  const TransferFunction tf = spheres_tf();
  const double radius = v.bounding_radius();
  for (bool ortho : {false, true})
    for (Method m : kAllMethods) {
      const double d = 0.9;
      const Camera cam = oblique(radius, ortho);
      RenderOptions o;
      o.method = m, o.width = 72, o.height = 64;
      if (m == Method::reference) o.reference_step = 1.0 / 8;  // keep the test fast
      Scene whole = make_scene(test::spheres(), tf, m, d, 32.0, default_window(v));
      const Frame want = test::render(whole, cam, o);
      const int cut = v.dims[0] / 2;
      auto pieces = render_pieces(v, cut, 1, tf, m, d, cam, o);
      // The camera sits on the +x side (azimuth 62): the piece [cut, n-1] is in front.
      ASSERT_GT(cam.position.x, 0);
      const Frame got = composite_front_to_back(pieces[1].frame, pieces[0].frame);
      test::Diff diff = test::compare(got, want);
      const double tol = m == Method::reference ? kReferenceRmse : kRmse;
      EXPECT_LT(diff.rmse, tol) << method_name(m) << " ortho " << ortho;
      EXPECT_LT(diff.max, kMax) << method_name(m) << " ortho " << ortho;
      if (diff.rmse >= tol) test::write_failure_images(std::string("pieces_") + method_name(m), got, want);
      // Both pieces drew something: the cut is crossed.
      double a0 = 0, a1 = 0;
      for (size_t i = 3; i < got.rgba.size(); i += 4) a0 += pieces[0].frame.rgba[i], a1 += pieces[1].frame.rgba[i];
      EXPECT_GT(a0, 10);
      EXPECT_GT(a1, 10);
    }
}

TEST(Pieces, EveryKernelPathAndEssSetting) {
  const Volume& v = test::spheres()->volume();
  const TransferFunction tf = spheres_tf();
  const Camera cam = oblique(v.bounding_radius(), false);
  Scene whole = make_scene(test::spheres(), tf, Method::preint, 0.5, 32.0, default_window(v));
  for (Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512})
    for (bool ess : {true, false}) {
      if (!isa_available(isa)) continue;
      RenderOptions o;
      o.method = Method::preint, o.width = 64, o.height = 64, o.isa = isa, o.ess = ess;
      const Frame want = test::render(whole, cam, o);
      auto pieces = render_pieces(v, 27, 1, tf, Method::preint, 0.5, cam, o);
      test::Diff diff = test::compare(composite_front_to_back(pieces[1].frame, pieces[0].frame), want);
      EXPECT_LT(diff.rmse, kRmse) << isa_name(isa) << " ess " << ess;
      EXPECT_LT(diff.max, kMax) << isa_name(isa) << " ess " << ess;
    }
}

TEST(Pieces, WithoutGhostPlanesTheEnteringSegmentReadsClampedSamples) {
  // The documented limit: without data one step beyond the own box, the segment that enters
  // a piece starts from a sample clamped to the piece's edge. Still close, but not equal.
  const Volume& v = test::spheres()->volume();
  const TransferFunction tf = spheres_tf();
  const Camera cam = oblique(v.bounding_radius(), false);
  RenderOptions o;
  o.method = Method::preint, o.width = 64, o.height = 64;
  Scene whole = make_scene(test::spheres(), tf, Method::preint, 0.9, 32.0, default_window(v));
  const Frame want = test::render(whole, cam, o);
  auto with = render_pieces(v, 32, 1, tf, Method::preint, 0.9, cam, o);
  auto without = render_pieces(v, 32, 0, tf, Method::preint, 0.9, cam, o);
  test::Diff dw = test::compare(composite_front_to_back(with[1].frame, with[0].frame), want);
  test::Diff dn = test::compare(composite_front_to_back(without[1].frame, without[0].frame), want);
  EXPECT_LT(dw.rmse, dn.rmse);
  EXPECT_LT(dn.rmse, 0.01);
}

TEST(Pieces, APieceTheRaysMissRendersNothing) {
  const Volume& v = test::spheres()->volume();
  RenderOptions o;
  o.method = Method::preint, o.width = 32, o.height = 32;
  const Vec3 h = v.extent() * 0.5;
  RenderOptions::Piece pc;
  pc.whole_lo = -h, pc.whole_hi = h;
  pc.own_lo = Vec3{1e6, -kInf, -kInf}, pc.own_hi = Vec3{kInf, kInf, kInf};  // outside the whole box
  o.piece = pc;
  Scene s = make_scene(test::spheres(), spheres_tf(), Method::preint, 0.5, std::nullopt);
  for (Isa isa : {Isa::scalar, Isa::automatic}) {
    o.isa = isa;
    Frame f = test::render(s, oblique(v.bounding_radius(), false), o);
    for (float x : f.rgba) ASSERT_EQ(x, 0.0f);
  }
}

}  // namespace
}  // namespace tauview

namespace tauview {
namespace {

TEST(Pieces, ShadedReferenceHonoursThePiece) {
  // The shaded reference's central differences at the cut read one plane beyond it: the ghost
  // plane supplies it, so the halves equal the whole up to the sub-steps' restart at the cut.
  const Volume& v = test::spheres()->volume();
  const TransferFunction tf = spheres_tf();
  for (bool ortho : {false, true}) {
    const Camera cam = oblique(v.bounding_radius(), ortho);
    RenderOptions o;
    o.method = Method::reference, o.width = 48, o.height = 40, o.reference_step = 1.0 / 8;
    o.shading.on = true;
    o.shading.headlight = false, o.shading.light_azimuth = 40, o.shading.light_elevation = 30;
    Scene whole = make_scene(test::spheres(), tf, Method::reference, 0.9, 32.0, default_window(v));
    const Frame want = test::render(whole, cam, o);
    auto pieces = render_pieces(v, v.dims[0] / 2, 1, tf, Method::reference, 0.9, cam, o);
    const Frame got = composite_front_to_back(pieces[1].frame, pieces[0].frame);
    test::Diff diff = test::compare(got, want);
    EXPECT_LT(diff.rmse, kReferenceRmse) << "ortho " << ortho;
    EXPECT_LT(diff.max, kMax) << "ortho " << ortho;
  }
}

}  // namespace
}  // namespace tauview

namespace tauview {
namespace {

// Shading's precomputed gradients over pieces: for 8-bit data the stored gradients' scale
// depends only on the spacing (PreparedVolume::gradient_scale()), so each piece stores the
// whole volume's gradients (the ghost plane supplies the central difference at the cut), and
// the halves equal the whole as unshaded ones do. A scale from each piece's own largest
// gradient (its one-sided ghost face doubling it) made neghip's halves differ by up to 28/255.
TEST(Pieces, ShadedTableMethodsOverPieces) {
  const Volume& v = test::spheres()->volume();
  const TransferFunction tf = spheres_tf();
  const int cut = v.dims[0] / 3;
  EXPECT_EQ(test::prepare(slab_x(v, 0, cut + 1))->gradient_scale(), test::spheres()->gradient_scale());
  for (Method m : {Method::standard, Method::preint, Method::preint_full})
    for (bool ortho : {false, true}) {
      const Camera cam = oblique(v.bounding_radius(), ortho);
      RenderOptions o;
      o.method = m, o.width = 72, o.height = 64;
      o.shading.on = true;
      o.shading.headlight = false, o.shading.light_azimuth = 40, o.shading.light_elevation = 30;
      Scene whole = make_scene(test::spheres(), tf, m, 0.9, 32.0, default_window(v), 256, true);
      const Frame want = test::render(whole, cam, o);
      auto pieces = render_pieces(v, cut, 1, tf, m, 0.9, cam, o);
      test::Diff diff = test::compare(composite_front_to_back(pieces[1].frame, pieces[0].frame), want);
      EXPECT_LT(diff.rmse, kRmse) << method_name(m) << " ortho " << ortho;
      EXPECT_LT(diff.max, kMax) << method_name(m) << " ortho " << ortho;
    }
}

}  // namespace
}  // namespace tauview
