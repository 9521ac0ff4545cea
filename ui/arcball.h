// The viewer's camera model: an arcball orientation (Shoemake's virtual trackball) plus zoom, pan
// and projection, turned into a renderer Camera by framed_camera(). No GL.
//
// Screen coordinates given to drag() are normalised: x in [-1, 1] left to right, y in [-1, 1]
// bottom to top, scaled by the shorter side so the ball is round. Dragging rotates the volume
// the way the pointer moves: a drag to the right turns the volume about +y (its front moves
// right).
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <optional>

#include "camera.h"
#include "vec3.h"

namespace tauview::ui {

// Unit quaternion, GLM's double-precision one: Quat{w, x, y, z}; q * r is the Hamilton product
// and q * v rotates a Vec3 (glm's operator*). kIdentity names the identity (a default Quat is
// the identity too, with GLM_FORCE_CTOR_INIT: see vec3.h).
using Quat = glm::dquat;
inline constexpr Quat kIdentity{1, 0, 0, 0};
Quat conjugate(const Quat& q);
Quat normalized(const Quat& q);
Quat quat_from_axis_angle(Vec3 axis, double radians);
Vec3 rotate(const Quat& q, Vec3 v);
// The rotation whose matrix has the given orthonormal columns.
Quat quat_from_basis(Vec3 col0, Vec3 col1, Vec3 col2);

class Arcball {
 public:
  // orientation rotates camera space (right = +x, up = +y, backward = +z) into world space.
  Quat orientation = kIdentity;
  double zoom = 1, fov_deg = 30, pan_x = 0, pan_y = 0;
  bool ortho = false;

  // Starts from the command line's orbit parameters.
  void set_orbit(const OrbitParams& p);
  // Starts from an explicit orientation (a session's camera), framed by p's zoom, fov, pan.
  void set_home(const Quat& orientation, const OrbitParams& p);
  // Back to the start view (what set_orbit gave, or the default).
  void reset();
  // Rotates for a pointer move from (x0, y0) to (x1, y1) (normalised screen coordinates).
  void drag(double x0, double y0, double x1, double y1);
  // Pans by a pointer move in normalised screen units (the view follows the pointer).
  void pan(double dx, double dy);
  // Multiplies zoom by 1.1^steps (wheel), clamped to [0.05, 50].
  void zoom_by(double steps);

  // The volume's rotation as seen by the camera (the inverse of `orientation`).
  Quat object_rotation() const { return conjugate(orientation); }
  Camera camera(double radius) const;

 private:
  OrbitParams home_;
  std::optional<Quat> home_orientation_;
};

// Shoemake's mapping of a screen point onto the unit sphere (a hyperbolic sheet outside it, so
// drags past the ball's edge still rotate smoothly).
Vec3 arcball_point(double x, double y);

}  // namespace tauview::ui
