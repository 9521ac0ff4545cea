// Command-line parsing shared by the subcommands, on CLI11. Every bad argument throws
// tauview::Error with one line naming the option; main() prints "tauview: <line>" and exits 1.
//
// Adding an option is a one-place change: one call in the function that declares its group
// (add_scene_options() and friends below, or the command's own spec in cmd_*.cpp), e.g.
//
//   p.option("--shade", "MODE", "lighting: off | headlight (default off)",
//            [&s](const std::string& v) { s.shade = parse_shade(v); });
//   p.flag("--frame-log", "print one line per frame", [&s] { s.frame_log = true; });
//
// That one declaration gives the option its name, its --help line (the help is generated from
// it) and the code that checks the value and stores it in the command's settings struct. A
// setting that a session file also holds gets one more line in the group's p.on_session() hook;
// the session's values are applied before the explicit options, so the command line wins.
// Errors from the read code are tauview::Error with the option's name ("--step must be ...").
#pragma once

#include <array>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera.h"
#include "session.h"
#include "io/volume_io.h"
#include "render.h"
#include "tables.h"
#include "transfer_function.h"

namespace CLI {
class App;
}

namespace tauview::cli {

// One command's parser. Options are read in the order they were declared (--session first),
// once each; a repeated option takes its last value.
class Parser {
 public:
  // `name` as typed ("tauview render"); `usage` is the first line of --help after the name.
  Parser(const std::string& name, const std::string& usage);
  ~Parser();
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;

  // An option with one value (--name V or --name=V). `read` checks and stores it; it throws
  // Error naming the option. `value_hint` shows in --help ("X,Y,Z", "FILE", ...).
  void option(const std::string& name, const std::string& value_hint, const std::string& help,
              std::function<void(const std::string&)> read);
  // An option without a value.
  void flag(const std::string& name, const std::string& help, std::function<void()> set);
  // Runs with the --session file's settings before any explicit option is read.
  void on_session(std::function<void(const Session&)> apply);

  // Returns false when --help was asked for (the help is printed on stdout; exit 0).
  // Throws Error for unknown options, missing values and bad values.
  bool parse(const std::vector<std::string>& argv);
  std::string help() const;

  std::vector<std::string> positional;  // VOLUME... and other operands
  std::optional<Session> session;       // from --session FILE

 private:
  std::unique_ptr<CLI::App> app_;
  std::vector<std::function<void(const Session&)>> session_hooks_;
};

// "X,Y,Z" positive integers / "a,b,c" finite numbers. Throw Error naming `what`.
std::array<int64_t, 3> parse_dims(const std::string& text, const std::string& what);
Vec3 parse_vec3(const std::string& text, const std::string& what);

double to_double(const std::string& text, const std::string& option);
int to_int(const std::string& text, const std::string& option);
std::array<float, 3> to_rgb(const std::string& text, const std::string& option);
// "W" or "WxH".
std::array<int, 2> to_size(const std::string& text, const std::string& option);
// The checks shared by render, the viewer and the bench.
int read_table_size(const std::string& text);
float read_ert(const std::string& text);
std::optional<double> read_threshold(const std::string& text);  // 0 = off
int read_threads(const std::string& text);

// [SECTION] Option groups shared by render, bench, info, convert and the viewer

// --dims --type --endian --spacing (and the session's raw settings).
void add_volume_options(Parser& p, RawOptions& raw);

struct SceneOptions {
  std::optional<std::string> tf_path;
  std::optional<TransferFunction> tf;  // from --session (--tf wins, see load_tf_or_default)
  // The best quality per millisecond the bench measured (README, "Classification methods").
  Method method = Method::preint_full;
  double step = 0.5;
  std::optional<double> threshold;
  float ert = 0.004f;
  std::optional<DataWindow> range;
  int table_size = 256;
  bool ess = true;
};
// --tf --method --step --threshold --ert --range --table-size --no-ess
void add_scene_options(Parser& p, SceneOptions& s);

struct CameraOptions {
  OrbitParams orbit;
  bool angles_given = false;       // --azimuth or --elevation
  std::optional<ViewState> view;   // the session's camera
};
// --azimuth --elevation --zoom --fov --ortho
void add_camera_options(Parser& p, CameraOptions& c);
// The session's camera (quaternion) unless --azimuth or --elevation is given; else orbit_camera.
Camera read_camera(const CameraOptions& c, double radius);

// --threads --isa --layout
void add_engine_options(Parser& p, RenderOptions& o);

// --shade --ambient --diffuse --specular --specular-power --light --segment-lighting
// --gradient-opacity (and the session's lighting). Setting a coefficient or the light alone does not turn shading on.
void add_shading_options(Parser& p, Shading& s);

// Loads the TF from the path (our JSON or a ParaView preset, see paraview_tf.h), or the volume's
// default TF.
TransferFunction load_tf_or_default(const std::optional<std::string>& path, const Volume& v);
// --tf, else the session's TF, else the volume's default.
TransferFunction load_tf_or_default(const SceneOptions& s, const Volume& v);

// A console progress bar on stderr for loading: drawn only when stderr is a terminal and the
// load has taken longer than a moment; the line is cleared when the object goes away, so errors
// stay one line.
class ConsoleProgress {
 public:
  explicit ConsoleProgress(std::string label, bool enabled = true);
  // Draws on `out` whether or not it is a terminal, once `delay_s` has passed (tests).
  ConsoleProgress(std::string label, std::FILE* out, double delay_s);
  ~ConsoleProgress();
  ConsoleProgress(const ConsoleProgress&) = delete;
  ConsoleProgress& operator=(const ConsoleProgress&) = delete;
  Progress callback();

 private:
  void draw(double fraction);
  std::string label_;
  std::FILE* out_ = stderr;
  double delay_s_ = 0.3;  // quick loads show nothing
  bool enabled_;
  bool drawn_ = false;
  double start_ = 0, last_ = 0;
};

}  // namespace tauview::cli
