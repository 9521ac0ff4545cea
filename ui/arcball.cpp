#include "arcball.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_access.hpp>
#include <glm/mat3x3.hpp>

namespace tauview::ui {

Quat conjugate(const Quat& q) { return glm::conjugate(q); }
Quat normalized(const Quat& q) {
  const double n = glm::length(q);
  return n > 0 ? q / n : kIdentity;
}
Quat quat_from_axis_angle(Vec3 axis, double radians) { return glm::angleAxis(radians, glm::normalize(axis)); }
Vec3 rotate(const Quat& q, Vec3 v) { return q * v; }

Quat quat_from_basis(Vec3 c0, Vec3 c1, Vec3 c2) {
  // glm::dmat3 takes columns; quat_cast is the trace-based conversion.
  return normalized(glm::quat_cast(glm::dmat3(c0, c1, c2)));
}

Vec3 arcball_point(double x, double y) {
  double r2 = x * x + y * y;
  // Inside r^2 < 1/2 the sphere; outside the hyperbola z = 1 / (2 r) that meets it smoothly.
  double z = r2 <= 0.5 ? std::sqrt(1.0 - r2) : 0.5 / std::sqrt(r2);
  return glm::normalize(Vec3{x, y, z});
}

void Arcball::set_orbit(const OrbitParams& p) {
  home_ = p;
  home_orientation_.reset();
  reset();
}

void Arcball::set_home(const Quat& q, const OrbitParams& p) {
  home_ = p;
  home_orientation_ = normalized(q);
  reset();
}

void Arcball::reset() {
  if (home_orientation_) {
    orientation = *home_orientation_;
  } else {
    Camera c = orbit_camera(home_, 1.0);
    orientation = quat_from_basis(c.right, c.up, -c.forward);
  }
  zoom = home_.zoom, fov_deg = home_.fov_deg, ortho = home_.ortho;
  pan_x = home_.pan_x, pan_y = home_.pan_y;
}

void Arcball::drag(double x0, double y0, double x1, double y1) {
  Vec3 a = arcball_point(x0, y0), b = arcball_point(x1, y1);
  Vec3 axis = glm::cross(a, b);
  double len = glm::length(axis);
  if (len < 1e-12) return;
  double angle = std::atan2(len, glm::dot(a, b));
  // The rotation the volume should make in camera space; the camera turns the opposite way.
  Quat r = quat_from_axis_angle(axis, angle);
  orientation = normalized(orientation * conjugate(r));
}

void Arcball::pan(double dx, double dy) {
  // pan is in units of the view height (which already includes zoom); normalised coordinates
  // span 2 over the view height, and a positive pan moves the volume right/up on screen.
  pan_x += dx / 2;
  pan_y += dy / 2;
}

void Arcball::zoom_by(double steps) { zoom = std::clamp(zoom * std::pow(1.1, steps), 0.05, 50.0); }

Camera Arcball::camera(double radius) const {
  Vec3 right = rotate(orientation, {1, 0, 0}), up = rotate(orientation, {0, 1, 0}),
       back = rotate(orientation, {0, 0, 1});
  return framed_camera(right, up, back, zoom, fov_deg, ortho, pan_x, pan_y, radius);
}

}  // namespace tauview::ui
