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
// it) and the code that checks the value and stores it in the command's settings. The settings
// shared by the commands, the session file and the viewer are one struct (app/settings/
// settings.h, which says what adding one takes); a --session file replaces them before the
// explicit options are read, so the command line wins.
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
#include "settings.h"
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
  void on_session(std::function<void(const Settings&)> apply);

  // Returns false when --help was asked for (the help is printed on stdout; exit 0).
  // Throws Error for unknown options, missing values and bad values.
  bool parse(const std::vector<std::string>& argv);
  std::string help() const;

  std::vector<std::string> positional;  // VOLUME... and other operands
  std::optional<Settings> session;      // from --session FILE

 private:
  std::unique_ptr<CLI::App> app_;
  std::vector<std::function<void(const Settings&)>> session_hooks_;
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
//
// Each group reads into the one Settings (settings.h) and takes the --session file's values for
// its part first.

// --dims --type --endian --spacing
void add_volume_options(Parser& p, Settings& s);
// --tf --method --step --threshold --ert --range --table-size --no-ess
void add_scene_options(Parser& p, Settings& s);
// --azimuth --elevation --zoom --fov --ortho --pan --orientation. An explicit --azimuth or
// --elevation drops the session's orientation (an orbit camera again).
void add_camera_options(Parser& p, Settings& s);
// --threads --isa --layout
void add_engine_options(Parser& p, Settings& s);
// --shade --ambient --diffuse --specular --specular-power --light --segment-lighting
// --gradient-opacity. Setting a coefficient or the light alone does not turn shading on.
void add_shading_options(Parser& p, Settings& s);
// --target-fps (15, 30 or 60)
void add_governor_options(Parser& p, Settings& s);
// Every group above: all of Settings but the volume (the operand) and an inline TF.
void add_settings_options(Parser& p, Settings& s);

// The command-line form of s for add_settings_options (with the volume as the operand first):
// parsing it gives s back, but for s.tf, which has no option (a session's or the viewer's TF).
std::vector<std::string> settings_to_args(const Settings& s);

// --tf, else the session's TF, else the volume's default.
TransferFunction load_tf_or_default(const Settings& s, const Volume& v);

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
