// The camera built from an inverse view-projection matrix (from_inverse_view_projection):
// the same rays and images as the orbit camera the matrix was made from, and an off-axis
// sub-frustum (as IceT gives each rank) renders exactly the crop of the full image.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "camera.h"
#include "error.h"
#include "render.h"
#include "test_util.h"

namespace tauview {
namespace {

// The frustum of a Camera: l, r, b, t on the near plane (perspective) or in world units (ortho).
struct Frustum {
  double l, r, b, t, n, f;
};

Frustum frustum_of(const Camera& c, int w, int h, double n, double f) {
  const double a = double(w) / double(h), he = c.half_extent, s = c.ortho ? 1.0 : n;
  return {-a * he * s, a * he * s, -he * s, he * s, n, f};
}

glm::dmat4 view_of(const Camera& c) {
  const Vec3 back = -c.forward;
  glm::dmat4 v(1.0);
  for (int i = 0; i < 3; ++i) v[i][0] = c.right[i], v[i][1] = c.up[i], v[i][2] = back[i];
  v[3][0] = -dot(c.right, c.position), v[3][1] = -dot(c.up, c.position), v[3][2] = -dot(back, c.position);
  return v;
}

glm::dmat4 inverse_vp(const Camera& c, const Frustum& fr) {
  const glm::dmat4 p = c.ortho ? glm::ortho(fr.l, fr.r, fr.b, fr.t, fr.n, fr.f) : glm::frustum(fr.l, fr.r, fr.b, fr.t, fr.n, fr.f);
  return glm::inverse(p * view_of(c));
}

// The sub-frustum of pixels [x0, x1) x [y0, y1) of a W x H image (row 0 at the top).
Frustum crop(const Frustum& f, int W, int H, int x0, int y0, int x1, int y1) {
  Frustum s = f;
  s.l = f.l + (f.r - f.l) * x0 / W, s.r = f.l + (f.r - f.l) * x1 / W;
  s.t = f.t - (f.t - f.b) * y0 / H, s.b = f.t - (f.t - f.b) * y1 / H;
  return s;
}

Camera orbit(double az, double el, bool ortho, double radius) {
  OrbitParams p;
  p.azimuth_deg = az, p.elevation_deg = el, p.ortho = ortho, p.zoom = 1.3;
  return orbit_camera(p, radius);
}

TEST(CameraMatrix, SameRaysAsTheOrbitCamera) {
  const int W = 80, H = 48;
  for (bool ortho : {false, true})
    for (double az : {0.0, 33.0, -120.0}) {
      const Camera c = orbit(az, 21, ortho, 40);
      // Ortho rays start on the near plane: near = 0 puts it through the camera position.
      const Camera m = from_inverse_view_projection(inverse_vp(c, frustum_of(c, W, H, ortho ? 0.0 : 1.0, 500)), ortho);
      EXPECT_EQ(m.ortho, ortho);
      for (int py = 0; py < H; py += 7)
        for (int px = 0; px < W; px += 9) {
          Vec3 o1, d1, o2, d2;
          c.ray(px, py, W, H, o1, d1);
          m.ray(px, py, W, H, o2, d2);
          EXPECT_LT(length(d1 - d2), 1e-6) << "ortho " << ortho << " az " << az << " pixel " << px << "," << py;
          EXPECT_LT(length(o1 - o2), 1e-6 * 40) << "ortho " << ortho << " az " << az;
        }
    }
}

TEST(CameraMatrix, RejectsADegenerateMatrix) {
  EXPECT_THROW(from_inverse_view_projection(glm::dmat4(0.0), false), Error);
  EXPECT_THROW(from_inverse_view_projection(glm::dmat4(0.0), true), Error);
}

RenderOptions options(Method m, int w, int h) {
  RenderOptions o;
  o.method = m, o.width = w, o.height = h;
  return o;
}

// Rays from the matrix differ from the orbit camera's by float rounding of the frame set-up
// (RayFrame's a, b, c from other double operations): sample positions move by ~1e-6 voxel, so
// pixels agree to ~1e-4 (a segment at an ERT or threshold edge may flip: the max allows one).
constexpr double kRmse = 2e-4, kMax = 0.02;

TEST(CameraMatrix, SameImageAsTheOrbitCamera) {
  auto pv = test::spheres();
  const double radius = pv->volume().bounding_radius();
  const int W = 96, H = 64;
  for (Method meth : {Method::preint, Method::standard})
    for (bool ortho : {false, true}) {
      Scene s = make_scene(pv, default_tf(pv->volume()), meth, 0.7, std::nullopt);
      const Camera c = orbit(33, 21, ortho, radius);
      const Camera m = from_inverse_view_projection(inverse_vp(c, frustum_of(c, W, H, ortho ? 0.0 : 0.5, 1000)), ortho);
      Frame a = test::render(s, c, options(meth, W, H)), b = test::render(s, m, options(meth, W, H));
      test::Diff d = test::compare(a, b);
      EXPECT_LT(d.rmse, kRmse) << method_name(meth) << " ortho " << ortho;
      EXPECT_LT(d.max, kMax) << method_name(meth) << " ortho " << ortho;
    }
}

TEST(CameraMatrix, AnOffAxisSubFrustumRendersTheCropOfTheFullImage) {
  auto pv = test::spheres();
  const double radius = pv->volume().bounding_radius();
  const int W = 96, H = 64, x0 = 24, y0 = 10, x1 = 80, y1 = 42;
  for (bool ortho : {false, true})
    for (bool ess : {true, false}) {
      Scene s = make_scene(pv, default_tf(pv->volume()), Method::preint, 0.7, std::nullopt);
      const Camera c = orbit(-50, 30, ortho, radius);
      const Frustum full = frustum_of(c, W, H, 0.5, 1000);
      const Camera cf = from_inverse_view_projection(inverse_vp(c, full), ortho);
      const Camera cs = from_inverse_view_projection(inverse_vp(c, crop(full, W, H, x0, y0, x1, y1)), ortho);
      if (!ortho) {
        EXPECT_NE(cs.center_x, 0.0);
        EXPECT_NE(cs.center_y, 0.0);
      }
      RenderOptions o = options(Method::preint, W, H);
      o.ess = ess;
      Frame f = test::render(s, cf, o);
      o.width = x1 - x0, o.height = y1 - y0;
      Frame sub = test::render(s, cs, o);
      Frame want;
      want.resize(x1 - x0, y1 - y0);
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
          for (int k = 0; k < 4; ++k) want.rgba[(size_t(y - y0) * want.width + (x - x0)) * 4 + k] = f.pixel(x, y)[k];
      test::Diff d = test::compare(sub, want);
      EXPECT_LT(d.rmse, kRmse) << "ortho " << ortho << " ess " << ess;
      EXPECT_LT(d.max, kMax) << "ortho " << ortho << " ess " << ess;
      if (d.rmse >= kRmse) test::write_failure_images(std::string("offaxis_") + (ortho ? "ortho" : "persp"), sub, want);
    }
}

}  // namespace
}  // namespace tauview
