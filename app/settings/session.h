// A session file: the settings (settings.h) as JSON, everything needed to reproduce a view.
// Used by `--session FILE` on all commands and by the viewer's Save/Load session. The JSON form
// of every setting is here and only here (session.cpp).
//
// {"volume": "path or builtin:NAME", "raw": {"dims": [x,y,z], "type": "uint8", "endian": "little",
//  "spacing": [sx,sy,sz]}, "tf": {...transfer function JSON...} | "TF file",
//  "camera": {"orientation": [w,x,y,z], "azimuth": 0, "elevation": 0, "zoom": 1, "fov": 30,
//             "ortho": false, "pan": [x,y]},
//  "method": "preint-full", "step": 0.5, "threshold": 32 | null, "window": [lo,hi] | null,
//  "table_size": 256, "ert": 0.004, "ess": true, "threads": 0, "isa": "auto",
//  "layout": "plain" | null, "shading": {"on", "ambient", "diffuse", "specular",
//  "specular_power", "light", "segments", "gradient_opacity"}, "target_fps": 30}
// Every key but "volume" may be left out (its setting keeps its default), so files written
// before a key existed still load. Relative volume and TF paths resolve against the session
// file's folder.
#pragma once

#include <string>

#include "settings.h"

namespace tauview {

class Json;

// Throw Error("<what>: ...") naming the bad key and problem.
Settings settings_from_json(const Json& j, const std::string& what, const std::string& base_dir);
Json settings_to_json(const Settings& s);
// The "shading" object of a session (its lighting parameters), also the bench rows' lighting
// columns (app/bench_output.cpp), so that a lighting setting has one JSON form.
Json shading_to_json(const Shading& l);
Settings load_session(const std::string& path);
// Writes atomically (a temporary file renamed); the volume and TF paths are stored relative to
// the session's folder when they lie inside it.
void save_session(const Settings& s, const std::string& path);

}  // namespace tauview
