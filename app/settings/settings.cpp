#include "settings.h"

#include <cmath>

#include <glm/gtc/quaternion.hpp>

namespace tauview {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Rotation matrix with columns c0, c1, c2 to a unit quaternion (w, x, y, z), by GLM's
// quat_cast (which picks the largest component for stability), with one canonical sign.
std::array<double, 4> quat_from_columns(Vec3 c0, Vec3 c1, Vec3 c2) {
  glm::dquat q = glm::quat_cast(glm::dmat3(c0, c1, c2));
  if (q.w < 0) q = -q;
  return {q.w, q.x, q.y, q.z};
}

}  // namespace

std::array<double, 4> orientation_of_orbit(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * kPi / 180.0, el = elevation_deg * kPi / 180.0;
  // The same frame orbit_camera builds.
  const Vec3 back{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
  const Vec3 right{std::cos(az), 0, -std::sin(az)};
  const Vec3 up = cross(back, right);
  return quat_from_columns(right, up, back);
}

Camera camera_for(const CameraSettings& c, double radius) {
  const OrbitParams& o = c.orbit;
  if (!c.orientation) return orbit_camera(o, radius);
  auto q = *c.orientation;
  double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 0) || !std::isfinite(n)) q = {1, 0, 0, 0}, n = 1;
  const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  const Vec3 right{1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
  const Vec3 up{2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
  const Vec3 back{2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
  return framed_camera(right, up, back, o.zoom, o.fov_deg, o.ortho, o.pan_x, o.pan_y, radius);
}

RenderOptions render_options_for(const Settings& s) {
  RenderOptions o;
  o.method = s.scene.method;
  o.ert = s.engine.ert;
  o.ess = s.engine.ess;
  o.threads = s.engine.threads;
  o.isa = s.engine.isa;
  o.layout = s.engine.layout.value_or(Layout::plain);
  o.shading = s.shading;
  return o;
}

}  // namespace tauview
