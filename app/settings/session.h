// A session file (JSON): everything needed to reproduce a view. Used by `--session FILE` on all
// commands and by the viewer's Save/Load session.
//
// {"volume": "path or builtin:NAME", "raw": {"dims": [x,y,z], "type": "uint8", "endian": "little",
//  "spacing": [sx,sy,sz]}, "tf": {...transfer function JSON...},
//  "camera": {"orientation": [w,x,y,z], "zoom": 1, "fov": 30, "ortho": false, "pan": [x,y]},
//  "method": "preint", "step": 0.5, "threshold": 32 | null, "ert": 0.004, "ess": true,
//  "window": [lo,hi] | null, "table_size": 256}
// Relative volume paths resolve against the session file's folder.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "camera.h"
#include "lighting.h"
#include "tables.h"
#include "transfer_function.h"
#include "io/volume_io.h"

namespace tauview {

class Json;

// A camera orientation as a unit quaternion (w, x, y, z) rotating camera space (right = +x,
// up = +y, backward = +z) into world space, plus the framing parameters.
struct ViewState {
  std::array<double, 4> orientation{1, 0, 0, 0};
  double zoom = 1, fov_deg = 30;
  bool ortho = false;
  double pan_x = 0, pan_y = 0;
};
ViewState view_from_orbit(const OrbitParams& p);
Camera camera_from_view(const ViewState& v, double radius);

struct Session {
  std::string volume;
  RawOptions raw;
  std::optional<TransferFunction> tf;  // absent: the volume's default TF
  ViewState view;
  Method method = Method::preint;
  double step = 0.5;
  std::optional<double> threshold;
  float ert = 0.004f;
  bool ess = true;
  std::optional<DataWindow> window;
  int table_size = 256;
  Shading shading;  // "shading": {"on", "ambient", "diffuse", "specular", "specular_power", "light"}
};

// Throw Error("<path>: ...") naming the bad key and problem.
Session session_from_json(const Json& j, const std::string& what, const std::string& base_dir);
Json session_to_json(const Session& s);
Session load_session(const std::string& path);
void save_session(const Session& s, const std::string& path);

}  // namespace tauview
