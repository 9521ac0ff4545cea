#include "camera.h"

#include <cmath>

#include <glm/vec4.hpp>

#include "error.h"

namespace tauview {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void Camera::ray(double px, double py, int width, int height, Vec3& origin, Vec3& dir) const {
  double nx = ((px + 0.5) / width * 2.0 - 1.0) * aspect_for(width, height) + center_x;
  double ny = 1.0 - (py + 0.5) / height * 2.0 + center_y;
  if (ortho) {
    origin = position + right * (nx * half_extent) + up * (ny * half_extent);
    dir = forward;
  } else {
    origin = position;
    dir = glm::normalize(forward + right * (nx * half_extent) + up * (ny * half_extent));
  }
}

namespace {

Vec3 unproject(const glm::dmat4& m, double x, double y, double z, double w = 1) {
  glm::dvec4 h = m * glm::dvec4(x, y, z, w);
  if (!(std::abs(h.w) > 1e-300)) throw Error("camera matrix maps a point to infinity");
  return {h.x / h.w, h.y / h.w, h.z / h.w};
}

}  // namespace

Camera from_inverse_view_projection(const glm::dmat4& inv_vp, bool ortho) {
  Camera c;
  c.ortho = ortho;
  // Perspective: the direction towards NDC (x, y) on the plane z = 0 is affine in (x, y) for any
  // frustum (the w row of the inverse projection does not depend on x, y): v = v00 + x vx + y vy.
  // Ortho: the origin on the near plane is affine in (x, y) in the same way.
  const double z = ortho ? -1.0 : 0.0;
  Vec3 base{0, 0, 0};
  if (!ortho) {
    // The eye: VP maps it to (0, 0, c, 0), so the inverse maps (0, 0, 1, 0) onto it.
    c.position = unproject(inv_vp, 0, 0, 1, 0);
    base = c.position;
  }
  const Vec3 p00 = unproject(inv_vp, 0, 0, z), v00 = p00 - base;
  const Vec3 vx = unproject(inv_vp, 1, 0, z) - p00, vy = unproject(inv_vp, 0, 1, z) - p00;
  const double hx = glm::length(vx), hy = glm::length(vy);
  if (!(hx > 1e-300 && hy > 1e-300)) throw Error("camera matrix has a degenerate image plane");
  c.right = vx * (1.0 / hx);
  c.up = vy * (1.0 / hy);
  c.aspect = hx / hy;
  if (ortho) {
    c.position = p00;
    c.forward = glm::normalize(unproject(inv_vp, 0, 0, 1) - p00);
    c.half_extent = hy;
    return c;
  }
  // v00 = l forward + cx right + cy up with forward orthogonal to right and up (a 2x2 solve, so
  // sheared bases decompose too).
  const double rr = glm::dot(c.right, c.right), ru = glm::dot(c.right, c.up), uu = glm::dot(c.up, c.up);
  const double det = rr * uu - ru * ru;
  if (!(std::abs(det) > 1e-12)) throw Error("camera matrix has a degenerate image plane");
  const double br = glm::dot(v00, c.right), bu = glm::dot(v00, c.up);
  const double cx = (br * uu - bu * ru) / det, cy = (bu * rr - br * ru) / det;
  const Vec3 w = v00 - c.right * cx - c.up * cy;
  const double l = glm::length(w);
  if (!(l > 1e-300)) throw Error("camera matrix looks along its image plane");
  c.forward = w * (1.0 / l);
  c.half_extent = hy / l;
  c.center_x = cx / hy;
  c.center_y = cy / hy;
  return c;
}

Camera framed_camera(Vec3 right, Vec3 up, Vec3 backward, double zoom, double fov_deg, bool ortho,
                     double pan_x, double pan_y, double radius) {
  if (!(radius > 0)) radius = 1;
  if (!(zoom > 0)) zoom = 1;
  Camera c;
  c.right = glm::normalize(right);
  c.up = glm::normalize(up);
  c.forward = -glm::normalize(backward);
  c.ortho = ortho;
  double half_fov = fov_deg * kPi / 360.0;
  double dist = ortho ? 3.0 * radius : radius / std::sin(half_fov);
  // The view height at the centre of the volume, used for panning in both projections.
  double view_half;
  if (ortho) {
    c.half_extent = radius / zoom;
    view_half = c.half_extent;
  } else {
    c.half_extent = std::tan(half_fov) / zoom;
    view_half = dist * c.half_extent;
  }
  Vec3 centre = c.right * (-pan_x * 2 * view_half) + c.up * (-pan_y * 2 * view_half);
  c.position = centre - c.forward * dist;
  return c;
}

Camera orbit_camera(const OrbitParams& p, double radius) {
  double az = p.azimuth_deg * kPi / 180.0, el = p.elevation_deg * kPi / 180.0;
  Vec3 back{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
  Vec3 right{std::cos(az), 0, -std::sin(az)};
  Vec3 up = glm::cross(back, right);
  return framed_camera(right, up, back, p.zoom, p.fov_deg, p.ortho, p.pan_x, p.pan_y, radius);
}

}  // namespace tauview
