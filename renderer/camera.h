// Cameras in world space. The volume's box is centred on the origin.
#pragma once

#include <glm/mat4x4.hpp>

#include "vec3.h"

namespace tauview {

struct Camera {
  Vec3 position{0, 0, 1};
  Vec3 forward{0, 0, -1};  // unit
  Vec3 right{1, 0, 0};     // unit, image +x
  Vec3 up{0, 1, 0};        // unit, image +y
  bool ortho = false;
  // Perspective: tan(vertical fov / 2). Ortho: half the view height in world units.
  double half_extent = 0.2679491924311227;  // tan(15 deg)
  // Horizontal over vertical half extent; 0: the image's width / height.
  double aspect = 0;
  // Off-axis frusta (vtkCamera's window centre, IceT's per-rank viewports): the image centre sits
  // at (center_x, center_y) half extents from the axis. A pixel with normalised device
  // coordinates (ndc_x, ndc_y) maps to sx = (ndc_x * aspect + center_x) * half_extent and
  // sy = (ndc_y + center_y) * half_extent: direction forward + sx right + sy up (perspective) or
  // origin position + sx right + sy up (ortho).
  double center_x = 0, center_y = 0;

  // Ray through pixel centre (px + 0.5, py + 0.5) of a W x H image, row 0 at the top.
  void ray(double px, double py, int width, int height, Vec3& origin, Vec3& dir) const;
  double aspect_for(int width, int height) const { return aspect > 0 ? aspect : double(width) / double(height); }
};

// The camera whose rays are those of an inverse view-projection matrix (OpenGL conventions:
// clip = VP * world, NDC in [-1, 1]^3, image row 0 at NDC y = +1). Perspective rays start at the
// eye (the point VP maps to w = 0); ortho rays start on the near plane (NDC z = -1). Any
// frustum-shaped projection works, off-axis ones included, as IceT's tiles and ParaView's
// composite projection produce. Throws Error when the matrix is degenerate.
Camera from_inverse_view_projection(const glm::dmat4& inv_vp, bool ortho);

// Orbit parameters, as on the command line. (0, 0) puts the camera on +z looking at the centre,
// image x = world +x, image y = world +y. Positive azimuth moves the camera towards +x, positive
// elevation towards +y. The distance makes the bounding sphere of radius R fill the view
// (perspective: tangent to the frustum); zoom > 1 magnifies (narrower fov, or smaller ortho
// height = 2R / zoom). pan shifts the view in units of the view height.
struct OrbitParams {
  double azimuth_deg = 0, elevation_deg = 0, zoom = 1, fov_deg = 30;
  bool ortho = false;
  double pan_x = 0, pan_y = 0;
  bool operator==(const OrbitParams&) const = default;
};

Camera orbit_camera(const OrbitParams& p, double radius);

// Same framing from an explicit orientation (rows: right, up, backward = -forward), as the
// viewer's arcball produces.
Camera framed_camera(Vec3 right, Vec3 up, Vec3 backward, double zoom, double fov_deg, bool ortho,
                     double pan_x, double pan_y, double radius);

}  // namespace tauview
