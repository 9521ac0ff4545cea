// The viewer's camera model: Shoemake arcball mapping, drag directions, pan, zoom and reset.
#include <gtest/gtest.h>

#include <cmath>

#include "arcball.h"

using namespace tauview;
using namespace tauview::ui;

namespace {
void expect_vec(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}
}  // namespace

TEST(Arcball, PointsAreOnTheUnitSphere) {
  for (double x : {-2.0, -0.5, 0.0, 0.3, 1.5})
    for (double y : {-1.0, 0.0, 0.7}) EXPECT_NEAR(length(arcball_point(x, y)), 1.0, 1e-12);
  expect_vec(arcball_point(0, 0), {0, 0, 1}, 1e-15);
}

TEST(Arcball, DefaultMatchesTheOrbitCamera) {
  Arcball a;
  a.set_orbit({});
  Camera c = a.camera(2.0), o = orbit_camera({}, 2.0);
  expect_vec(c.position, o.position, 1e-12);
  expect_vec(c.forward, o.forward, 1e-12);
  expect_vec(c.up, o.up, 1e-12);
  OrbitParams p;
  p.azimuth_deg = 40, p.elevation_deg = -25, p.zoom = 1.5, p.ortho = true;
  a.set_orbit(p);
  c = a.camera(3.0), o = orbit_camera(p, 3.0);
  expect_vec(c.position, o.position, 1e-9);
  expect_vec(c.right, o.right, 1e-9);
  EXPECT_EQ(c.ortho, true);
  EXPECT_NEAR(c.half_extent, o.half_extent, 1e-12);
}

TEST(Arcball, DragRightRotatesTheVolumeAboutPlusY) {
  Arcball a;
  a.set_orbit({});
  a.drag(0, 0, 0.2, 0);
  Quat r = a.object_rotation();
  // Axis +y, positive angle: the volume's front (+z) turns towards +x.
  double angle = 2 * std::acos(std::clamp(r.w, -1.0, 1.0));
  EXPECT_GT(angle, 0.1);
  expect_vec(normalize(Vec3{r.x, r.y, r.z}), {0, 1, 0}, 1e-12);
  // On screen: the world point facing the camera moves right (camera-space x > 0).
  Vec3 front_in_camera = rotate(conjugate(a.orientation), {0, 0, 1});
  EXPECT_GT(front_in_camera.x, 0.1);
  EXPECT_NEAR(front_in_camera.y, 0.0, 1e-12);
  // Equivalently the camera orbits towards -x (negative azimuth).
  EXPECT_LT(a.camera(1.0).position.x, 0.0);
}

TEST(Arcball, DragUpRotatesAboutMinusX) {
  Arcball a;
  a.set_orbit({});
  a.drag(0, 0, 0, 0.2);
  Vec3 front_in_camera = rotate(conjugate(a.orientation), {0, 0, 1});
  EXPECT_GT(front_in_camera.y, 0.1);  // the front moves up with the pointer
  EXPECT_NEAR(front_in_camera.x, 0.0, 1e-12);
}

TEST(Arcball, DragBackReturnsAndResetRestores) {
  Arcball a;
  OrbitParams p;
  p.azimuth_deg = 10;
  a.set_orbit(p);
  Quat q0 = a.orientation;
  a.drag(0.1, 0.1, 0.4, -0.2);
  a.drag(0.4, -0.2, 0.1, 0.1);
  EXPECT_NEAR(std::abs(a.orientation.w * q0.w + a.orientation.x * q0.x + a.orientation.y * q0.y + a.orientation.z * q0.z),
              1.0, 1e-12);
  a.drag(0, 0, 0.5, 0.5);
  a.zoom_by(3);
  a.pan(0.2, 0);
  a.reset();
  Camera c = a.camera(1.0), o = orbit_camera(p, 1.0);
  expect_vec(c.position, o.position, 1e-12);
  EXPECT_EQ(a.zoom, 1.0);
  EXPECT_EQ(a.pan_x, 0.0);
}

TEST(Arcball, ZoomClampedAndPanFollowsThePointer) {
  Arcball a;
  a.set_orbit({});
  a.zoom_by(1000);
  EXPECT_EQ(a.zoom, 50.0);
  a.zoom_by(-2000);
  EXPECT_EQ(a.zoom, 0.05);
  a.reset();
  // Dragging right by half the view height moves the centre of the volume right on screen:
  // the camera looks at a point to the volume's left.
  a.pan(1.0, 0);
  EXPECT_NEAR(a.pan_x, 0.5, 1e-15);
  Camera c = a.camera(1.0);
  EXPECT_LT(c.position.x, 0.0);
}

// The quaternion helpers (GLM underneath) against hand-worked rotations: 90 degrees about +z
// takes +x to +y; the basis of a rotation gives back the rotation (up to sign); the identity is
// the default.
TEST(Arcball, QuaternionHelpersAgainstKnownRotations) {
  EXPECT_EQ(Arcball{}.orientation, kIdentity);
  const double pi = 3.14159265358979323846;
  Quat qz = quat_from_axis_angle({0, 0, 2}, pi / 2);
  expect_vec(rotate(qz, {1, 0, 0}), {0, 1, 0}, 1e-15);
  expect_vec(rotate(qz, {0, 0, 3}), {0, 0, 3}, 1e-15);
  EXPECT_NEAR(qz.w, std::cos(pi / 4), 1e-15);
  EXPECT_NEAR(qz.z, std::sin(pi / 4), 1e-15);
  for (auto [axis, angle] : {std::pair{Vec3{1, 2, 3}, 0.7}, {Vec3{-1, 0, 0.2}, 2.9}, {Vec3{0, 1, 0}, -3.1}}) {
    Quat q = quat_from_axis_angle(axis, angle);
    Quat b = quat_from_basis(rotate(q, {1, 0, 0}), rotate(q, {0, 1, 0}), rotate(q, {0, 0, 1}));
    EXPECT_NEAR(std::abs(q.w * b.w + q.x * b.x + q.y * b.y + q.z * b.z), 1.0, 1e-12);
    // q * conjugate(q) is the identity; rotating by q then by its conjugate gives the vector back.
    Quat one = q * conjugate(q);
    EXPECT_NEAR(one.w, 1, 1e-15);
    expect_vec(rotate(conjugate(q), rotate(q, {0.3, -2, 5})), {0.3, -2, 5}, 1e-13);
  }
  EXPECT_EQ(normalized(Quat{0, 0, 0, 0}), kIdentity);
}
