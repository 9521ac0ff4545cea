// One settings model: what to show and how (volume, TF, camera, scene, engine, lighting). It is
// the source of truth that the command line (app/cli.h), the session file (session.h), the viewer
// (ui/viewer_controller.h) and the bench read and write; the renderer gets only the narrow inputs
// derived from it here (bake_params_for, render_options_for, camera_for).
//
// Adding a setting: one field below (with its default), its JSON key in session.cpp
// (settings_to_json / settings_from_json), its option in app/cli.cpp (the group that declares
// it, and settings_to_args), and a non-default value in tests/settings_test.cpp's fixture. The
// test counts each struct's fields (tests/settings_test.cpp), so a field added without its
// JSON and CLI forms fails it, as does a round trip that loses it.
//
// Each field names its option and its session key ("--step | step").
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "camera.h"
#include "io/volume_io.h"
#include "lighting.h"
#include "prepared_volume.h"
#include "render.h"
#include "tables.h"
#include "transfer_function.h"

namespace tauview {

struct CameraSettings {
  // --azimuth --elevation --zoom --fov --ortho --pan | camera.{azimuth, elevation, zoom, fov,
  // ortho, pan}: an orbit camera around the volume's bounding sphere.
  OrbitParams orbit;
  // --orientation W,X,Y,Z | camera.orientation: camera space (right = +x, up = +y, backward =
  // +z) to world space as a unit quaternion, as the viewer's arcball saves it. When set it
  // replaces the orbit's azimuth and elevation (an explicit --azimuth or --elevation clears it).
  std::optional<std::array<double, 4>> orientation;
  bool operator==(const CameraSettings&) const = default;
};

// What the scene's tables are baked from (a change re-bakes them).
struct SceneSettings {
  // The best quality per millisecond the bench measured (README, "Classification methods").
  Method method = Method::preint_full;  // --method | method
  double step = 0.5;                    // --step | step: sample distance d in world units
  std::optional<double> threshold;      // --threshold (0 = off) | threshold (null = off)
  std::optional<DataWindow> window;     // --range LO,HI | window (null: the volume's default)
  int table_size = 256;                 // --table-size | table_size
  bool operator==(const SceneSettings&) const = default;
};

struct EngineSettings {
  float ert = 0.004f;            // --ert (0 = off) | ert
  bool ess = true;               // --no-ess | ess
  int threads = 0;               // --threads | threads (0 = all cores)
  Isa isa = Isa::automatic;      // --isa | isa
  // --layout | layout (null: the command chooses: plain for render, by memory in the viewer).
  std::optional<Layout> layout;
  bool operator==(const EngineSettings&) const = default;
};

struct Settings {
  std::string volume;                   // VOLUME operand | volume (a path or builtin:NAME)
  RawOptions raw;                       // --dims --type --endian --spacing | raw
  // --tf FILE | tf as a string: a TF file (ours or a ParaView preset), read with the volume so
  // that presets over [0, 1] stretch to its range. At most one of tf_path and tf is set: --tf
  // clears a session's tf, and a session sets one or the other.
  std::optional<std::string> tf_path;
  // tf as an object (no option): the TF itself, as the viewer saves it. Neither set: the
  // volume's default TF.
  std::optional<TransferFunction> tf;
  CameraSettings camera;
  SceneSettings scene;
  EngineSettings engine;
  // --shade --ambient --diffuse --specular --specular-power --light --segment-lighting
  // --gradient-opacity | shading.{on, ambient, diffuse, specular, specular_power, light,
  // segments, gradient_opacity}
  Shading shading;
  // --target-fps | target_fps: the frame-time governor's target (viewer, interactive bench).
  double target_fps = 30;
  bool operator==(const Settings&) const = default;
};

// [SECTION] What the renderer gets

// The one place BakeParams are derived from the settings (the renderer's bake_params: the
// method's tables, the lighting tables when shading is on; the volume's default window).
BakeParams bake_params_for(const Settings& s, const Volume& v);
// bake_scene for these settings (the one bake + classify).
Scene make_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf, const Settings& s);
// Method, ERT, ESS, threads, ISA, layout (plain when unset) and lighting; width and height as
// RenderOptions' defaults (the caller sets the image size).
RenderOptions render_options_for(const Settings& s);
// The settings' camera for a volume of this bounding radius: the orientation when set (with
// the orbit's framing: zoom, fov, ortho, pan), else the orbit camera.
Camera camera_for(const CameraSettings& c, double radius);

// The unit quaternion (w, x, y, z) of an orbit camera's frame (as orbit_camera builds it).
std::array<double, 4> orientation_of_orbit(double azimuth_deg, double elevation_deg);

}  // namespace tauview
