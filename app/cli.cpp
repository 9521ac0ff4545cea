#include "cli.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <unistd.h>

#include "error.h"
#include "io/paraview_tf.h"

namespace tauview::cli {

namespace {

// --help as "usage: tauview render VOLUME -o OUT [options]" and the option list; CLI11's own
// usage line would list [OPTIONS] and the hidden operands.
class HelpFormatter : public CLI::Formatter {
 public:
  explicit HelpFormatter(std::string usage) : usage_(std::move(usage)) {}
  std::string make_usage(const CLI::App* app, std::string) const override {
    return "usage: " + app->get_name() + " " + usage_ + "\n";
  }
  std::string make_description(const CLI::App*) const override { return ""; }

 private:
  std::string usage_;
};

// The option a CLI11 message is about: its first word that starts with '-'.
std::string option_in(const std::string& message) {
  size_t b = message.find('-');
  while (b != std::string::npos && b > 0 && message[b - 1] != ' ') b = message.find('-', b + 1);
  if (b == std::string::npos) return "";
  size_t e = message.find_first_of(" :,", b);
  return message.substr(b, e == std::string::npos ? std::string::npos : e - b);
}

}  // namespace

Parser::Parser(const std::string& name, const std::string& usage) : app_(std::make_unique<CLI::App>("", name)) {
  app_->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // Unknown options are collected and reported in our words (parse()).
  app_->allow_extras();
  auto f = std::make_shared<HelpFormatter>(usage);
  f->column_width(26);
  f->label("OPTIONS", "");
  app_->formatter(f);
  app_->set_help_flag("-h,--help", "show this help");
  app_->add_option("operands", positional)->group("");  // VOLUME... (the usage line names them)
  // --session is declared first so that its settings are in place before any explicit option
  // is read (CLI11 reads options in declaration order): the command line wins.
  option("--session", "FILE", "session file: defaults for volume, TF, camera and render settings",
         [this](const std::string& path) {
           session = load_session(path);
           for (auto& apply : session_hooks_) apply(*session);
         });
}

Parser::~Parser() = default;

void Parser::option(const std::string& name, const std::string& value_hint, const std::string& help,
                    std::function<void(const std::string&)> read) {
  app_->add_option_function<std::string>(name, std::move(read), help)->type_name(value_hint);
}

void Parser::flag(const std::string& name, const std::string& help, std::function<void()> set) {
  app_->add_flag_callback(name, std::move(set), help);
}

void Parser::on_session(std::function<void(const Settings&)> apply) { session_hooks_.push_back(std::move(apply)); }

std::string Parser::help() const { return app_->help(); }

bool Parser::parse(const std::vector<std::string>& argv) {
  // Before parsing: CLI11 reads the options (a bad --session among them) before it looks at --help.
  for (const std::string& a : argv) {
    if (a == "--") break;
    if (a == "-h" || a == "--help") {
      std::fputs(help().c_str(), stdout);
      return false;
    }
  }
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 takes them last first
  try {
    app_->parse(reversed);
  } catch (const CLI::ArgumentMismatch& e) {
    throw Error("option " + option_in(e.what()) + " needs a value");
  } catch (const CLI::ParseError& e) {
    throw Error(e.what());
  }
  std::vector<std::string> rest = app_->remaining();
  if (!rest.empty()) {
    std::string name = rest[0].substr(0, rest[0].find('='));
    throw Error("unknown option " + name + " (see --help)");
  }
  return true;
}

// [SECTION] X,Y,Z values (application policy: here, not in the renderer's io/)


namespace {

template <class T, class Parse>
std::array<T, 3> parse3(const std::string& text, const std::string& what, Parse parse) {
  std::array<T, 3> out{};
  size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    size_t comma = text.find(',', pos);
    std::string part = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (part.empty() || (i < 2 && comma == std::string::npos) || (i == 2 && comma != std::string::npos))
      throw Error(what + ": expected three comma-separated values, got '" + text + "'");
    if (!parse(part, out[size_t(i)])) throw Error(what + ": '" + part + "' is not a valid number");
    pos = comma + 1;
  }
  return out;
}

}  // namespace

std::array<int64_t, 3> parse_dims(const std::string& text, const std::string& what) {
  auto d = parse3<int64_t>(text, what, [](const std::string& s, int64_t& v) {
    errno = 0;
    char* end = nullptr;
    long long x = std::strtoll(s.c_str(), &end, 10);
    if (errno || *end || end == s.c_str()) return false;
    v = x;
    return true;
  });
  for (auto x : d)
    if (x <= 0) throw Error(what + ": dimensions must be positive, got '" + text + "'");
  return d;
}

Vec3 parse_vec3(const std::string& text, const std::string& what) {
  auto a = parse3<double>(text, what, [](const std::string& s, double& v) {
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return *end == 0 && end != s.c_str() && std::isfinite(v);
  });
  return {a[0], a[1], a[2]};
}

double to_double(const std::string& text, const std::string& option) {
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end || errno || !std::isfinite(v))
    throw Error("--" + option + ": '" + text + "' is not a number");
  return v;
}

int to_int(const std::string& text, const std::string& option) {
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end || errno || v < -(1L << 30) || v > (1L << 30))
    throw Error("--" + option + ": '" + text + "' is not an integer");
  return int(v);
}

std::array<float, 3> to_rgb(const std::string& text, const std::string& option) {
  Vec3 v = parse_vec3(text, "--" + option);
  return {float(v.x), float(v.y), float(v.z)};
}

std::array<int, 2> to_size(const std::string& text, const std::string& option) {
  auto x = text.find('x');
  int w = to_int(text.substr(0, x), option);
  int h = x == std::string::npos ? w : to_int(text.substr(x + 1), option);
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    throw Error("--" + option + ": size must be between 1 and 16384 per side, got '" + text + "'");
  return {w, h};
}

int read_table_size(const std::string& text) {
  int n = to_int(text, "table-size");
  if (n != 256 && n != 1024 && n != 4096) throw Error("--table-size must be 256, 1024 or 4096");
  return n;
}

float read_ert(const std::string& text) {
  double e = to_double(text, "ert");
  if (!(e >= 0 && e < 1)) throw Error("--ert must be in [0, 1)");
  return float(e);
}

std::optional<double> read_threshold(const std::string& text) {
  double t = to_double(text, "threshold");
  return t != 0 ? std::optional<double>(t) : std::nullopt;
}

int read_threads(const std::string& text) {
  int n = to_int(text, "threads");
  if (n < 1 || n > 1024) throw Error("--threads must be between 1 and 1024");
  return n;
}

void add_volume_options(Parser& p, Settings& s) {
  RawOptions& raw = s.raw;
  p.option("--dims", "X,Y,Z", "raw volume dimensions (default: from a name_XxYxZ_type.raw file name)",
           [&raw](const std::string& v) { raw.dims = parse_dims(v, "--dims"); });
  p.option("--type", "T", "raw sample type: uint8 | uint16 | int16 | float32",
           [&raw](const std::string& v) { raw.type = parse_sample_type(v); });
  p.option("--endian", "E", "raw byte order: little (default) | big", [&raw](const std::string& v) {
    if (v != "big" && v != "little") throw Error("--endian: expected little or big, got '" + v + "'");
    raw.big_endian = v == "big";
  });
  p.option("--spacing", "SX,SY,SZ", "voxel spacing (default 1,1,1 or the file's)", [&raw](const std::string& v) {
    Vec3 sp = parse_vec3(v, "--spacing");
    if (!(sp.x > 0 && sp.y > 0 && sp.z > 0)) throw Error("--spacing: each spacing must be positive");
    raw.spacing = sp;
  });
  p.on_session([&s](const Settings& ses) { s.volume = ses.volume, s.raw = ses.raw; });
}

void add_scene_options(Parser& p, Settings& s) {
  SceneSettings& sc = s.scene;
  p.option("--tf", "FILE", "transfer function JSON or ParaView preset (default: derived from the volume)",
           [&s](const std::string& v) { s.tf_path = v, s.tf.reset(); });
  p.option("--method", "M", "preint-full (default) | standard | preint (= paper) | preint-simple | preint-exact | reference",
           [&sc](const std::string& v) { sc.method = parse_method(v); });
  p.option("--step", "D", "sample distance d in world units (default 0.5)", [&sc](const std::string& v) {
    sc.step = to_double(v, "step");
    if (!(sc.step >= 1e-3 && sc.step <= 1e3)) throw Error("--step must be between 0.001 and 1000");
  });
  p.option("--threshold", "T", "skip segments with s_max below this data value (0 = off)",
           [&sc](const std::string& v) { sc.threshold = read_threshold(v); });
  p.option("--ert", "E", "early ray termination translucency (default 0.004, 0 = off)",
           [&s](const std::string& v) { s.engine.ert = read_ert(v); });
  p.option("--range", "LO,HI", "data window mapped onto the table (default: type range / value range)",
           [&sc](const std::string& v) {
             auto c = v.find(',');
             if (c == std::string::npos) throw Error("--range: expected lo,hi");
             DataWindow w{to_double(v.substr(0, c), "range"), to_double(v.substr(c + 1), "range")};
             if (!(w.hi > w.lo)) throw Error("--range: lo must be below hi");
             sc.window = w;
           });
  p.option("--table-size", "N", "summed table entries: 256 | 1024 | 4096",
           [&sc](const std::string& v) { sc.table_size = read_table_size(v); });
  p.flag("--no-ess", "disable empty-space skipping", [&s] { s.engine.ess = false; });
  p.on_session([&s](const Settings& ses) {
    s.tf_path = ses.tf_path, s.tf = ses.tf, s.scene = ses.scene;
    s.engine.ert = ses.engine.ert, s.engine.ess = ses.engine.ess;
  });
}

void add_camera_options(Parser& p, Settings& s) {
  CameraSettings& c = s.camera;
  p.option("--azimuth", "DEG", "camera azimuth in degrees (0 = on +z)", [&c](const std::string& v) {
    c.orbit.azimuth_deg = to_double(v, "azimuth"), c.orientation.reset();
  });
  p.option("--elevation", "DEG", "camera elevation in degrees", [&c](const std::string& v) {
    c.orbit.elevation_deg = to_double(v, "elevation"), c.orientation.reset();
  });
  p.option("--zoom", "Z", "magnification (default 1: bounding sphere fills the view)", [&c](const std::string& v) {
    c.orbit.zoom = to_double(v, "zoom");
    if (!(c.orbit.zoom > 0)) throw Error("--zoom must be positive");
  });
  p.option("--fov", "DEG", "vertical field of view in degrees (default 30)", [&c](const std::string& v) {
    c.orbit.fov_deg = to_double(v, "fov");
    if (!(c.orbit.fov_deg > 0 && c.orbit.fov_deg < 180)) throw Error("--fov must be between 0 and 180 degrees");
  });
  p.flag("--ortho", "orthographic projection", [&c] { c.orbit.ortho = true; });
  p.option("--pan", "X,Y", "shift the view, in units of its height (default 0,0)", [&c](const std::string& v) {
    auto k = v.find(',');
    if (k == std::string::npos) throw Error("--pan: expected x,y");
    c.orbit.pan_x = to_double(v.substr(0, k), "pan"), c.orbit.pan_y = to_double(v.substr(k + 1), "pan");
  });
  p.option("--orientation", "W,X,Y,Z", "camera orientation as a quaternion (a session's; wins over the angles)",
           [&c](const std::string& v) {
             std::array<double, 4> q{};
             size_t pos = 0;
             for (int i = 0; i < 4; ++i) {
               size_t k = v.find(',', pos);
               if ((i < 3) != (k != std::string::npos)) throw Error("--orientation: expected w,x,y,z");
               q[size_t(i)] = to_double(v.substr(pos, k == std::string::npos ? std::string::npos : k - pos), "orientation");
               pos = k + 1;
             }
             double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
             if (!(n > 1e-6)) throw Error("--orientation must be a non-zero quaternion");
             c.orientation = q;
           });
  p.on_session([&c](const Settings& ses) { c = ses.camera; });
}

void add_engine_options(Parser& p, Settings& s) {
  EngineSettings& e = s.engine;
  p.option("--threads", "N", "render threads (default: all cores)",
           [&e](const std::string& v) { e.threads = read_threads(v); });
  p.option("--isa", "ISA", "scalar | sse4 | avx2 | avx512 | auto", [&e](const std::string& v) { e.isa = parse_isa(v); });
  p.option("--layout", "L", "voxel layout: plain | redundant",
           [&e](const std::string& v) { e.layout = parse_layout(v); });
  p.on_session([&e](const Settings& ses) {
    e.threads = ses.engine.threads, e.isa = ses.engine.isa, e.layout = ses.engine.layout;
  });
}

void add_shading_options(Parser& p, Settings& set) {
  Shading& s = set.shading;
  p.flag("--shade", "gradient lighting (Blinn-Phong, two-sided; off by default)", [&s] { s.on = true; });
  auto coeff = [&p](const char* name, const char* help, double& out) {
    p.option(name, "K", help, [&out, name](const std::string& v) {
      out = to_double(v, name + 2);
      if (!(out >= 0 && out <= 10)) throw Error(std::string(name) + " must be between 0 and 10");
    });
  };
  coeff("--ambient", "ambient coefficient (default 0.1)", s.ambient);
  coeff("--diffuse", "diffuse coefficient (default 0.7)", s.diffuse);
  coeff("--specular", "specular coefficient (default 0.2)", s.specular);
  p.option("--specular-power", "P", "specular power (default 10)", [&s](const std::string& v) {
    s.specular_power = to_double(v, "specular-power");
    if (!(s.specular_power >= 1 && s.specular_power <= 128)) throw Error("--specular-power must be between 1 and 128");
  });
  p.option("--light", "head|fixed:AZ,EL", "light: a headlight (default) or fixed in the scene, from AZ,EL degrees",
           [&s](const std::string& v) { parse_light(v, s); });
  p.option("--segment-lighting", "MODE", "pre-integrated segments: interpolated (default) | constant",
           [&s](const std::string& v) { s.segments = parse_segment_lighting(v); });
  p.option("--gradient-opacity", "LO,HI|off",
           "scale opacity by the gradient magnitude: 0 at LO, 1 from HI (data units per world unit; default off)",
           [&s](const std::string& v) { parse_gradient_opacity(v, s); });
  p.on_session([&s](const Settings& ses) { s = ses.shading; });
}

void add_governor_options(Parser& p, Settings& s) {
  p.option("--target-fps", "FPS", "the frame-time governor's target while interacting: 15 | 30 (default) | 60",
           [&s](const std::string& v) {
             s.target_fps = to_double(v, "target-fps");
             if (s.target_fps != 15 && s.target_fps != 30 && s.target_fps != 60)
               throw Error("--target-fps must be 15, 30 or 60");
           });
  p.on_session([&s](const Settings& ses) { s.target_fps = ses.target_fps; });
}

void add_settings_options(Parser& p, Settings& s) {
  add_volume_options(p, s);
  add_scene_options(p, s);
  add_camera_options(p, s);
  add_engine_options(p, s);
  add_shading_options(p, s);
  add_governor_options(p, s);
}

std::vector<std::string> settings_to_args(const Settings& s) {
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  std::vector<std::string> a;
  auto opt = [&a](const char* name, const std::string& v) { a.push_back(name), a.push_back(v); };
  if (!s.volume.empty()) a.push_back(s.volume);
  const RawOptions& r = s.raw;
  if (r.dims) opt("--dims", std::to_string((*r.dims)[0]) + "," + std::to_string((*r.dims)[1]) + "," + std::to_string((*r.dims)[2]));
  opt("--type", sample_type_name(r.type));
  opt("--endian", r.big_endian ? "big" : "little");
  if (r.spacing) opt("--spacing", num(r.spacing->x) + "," + num(r.spacing->y) + "," + num(r.spacing->z));
  if (s.tf_path) opt("--tf", *s.tf_path);
  const SceneSettings& sc = s.scene;
  opt("--method", method_name(sc.method));
  opt("--step", num(sc.step));
  opt("--threshold", sc.threshold ? num(*sc.threshold) : "0");
  if (sc.window) opt("--range", num(sc.window->lo) + "," + num(sc.window->hi));
  opt("--table-size", std::to_string(sc.table_size));
  const OrbitParams& o = s.camera.orbit;
  opt("--azimuth", num(o.azimuth_deg));
  opt("--elevation", num(o.elevation_deg));
  // After the angles, which drop an orientation.
  if (s.camera.orientation) {
    const auto& q = *s.camera.orientation;
    opt("--orientation", num(q[0]) + "," + num(q[1]) + "," + num(q[2]) + "," + num(q[3]));
  }
  opt("--zoom", num(o.zoom));
  opt("--fov", num(o.fov_deg));
  if (o.ortho) a.push_back("--ortho");
  opt("--pan", num(o.pan_x) + "," + num(o.pan_y));
  const EngineSettings& e = s.engine;
  opt("--ert", num(double(e.ert)));
  if (!e.ess) a.push_back("--no-ess");
  if (e.threads > 0) opt("--threads", std::to_string(e.threads));  // 0: all cores, the default
  opt("--isa", isa_name(e.isa));
  if (e.layout) opt("--layout", layout_name(*e.layout));
  const Shading& l = s.shading;
  if (l.on) a.push_back("--shade");
  opt("--ambient", num(l.ambient));
  opt("--diffuse", num(l.diffuse));
  opt("--specular", num(l.specular));
  opt("--specular-power", num(l.specular_power));
  opt("--light", l.headlight ? std::string("head") : "fixed:" + num(l.light_azimuth) + "," + num(l.light_elevation));
  opt("--segment-lighting", segment_lighting_name(l.segments));
  opt("--gradient-opacity", l.gradient_opacity ? num(l.gradient_lo) + "," + num(l.gradient_hi) : std::string("off"));
  opt("--target-fps", num(s.target_fps));
  return a;
}

TransferFunction load_tf_or_default(const Settings& s, const Volume& v) {
  if (s.tf_path) return load_any_tf(*s.tf_path, &v);
  if (s.tf) return *s.tf;
  return default_tf(v);
}

namespace {
double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ConsoleProgress::ConsoleProgress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && isatty(2)), start_(now_s()) {}

ConsoleProgress::ConsoleProgress(std::string label, std::FILE* out, double delay_s)
    : label_(std::move(label)), out_(out), delay_s_(delay_s), enabled_(true), start_(now_s()) {}

ConsoleProgress::~ConsoleProgress() {
  if (drawn_) std::fprintf(out_, "\r\033[K"), std::fflush(out_);
}

Progress ConsoleProgress::callback() {
  if (!enabled_) return {};
  return [this](double f) { draw(f); };
}

void ConsoleProgress::draw(double fraction) {
  double t = now_s();
  // Quick loads show nothing; then at most ten updates a second.
  if (t - start_ < delay_s_ || (drawn_ && t - last_ < 0.1 && fraction < 1)) return;
  last_ = t;
  drawn_ = true;
  constexpr int kWidth = 30;
  int filled = int(std::clamp(fraction, 0.0, 1.0) * kWidth + 0.5);
  std::string label = label_.size() > 40 ? "..." + label_.substr(label_.size() - 37) : label_;
  std::fprintf(out_, "\r%s [%s%s] %3d%%", label.c_str(), std::string(size_t(filled), '#').c_str(),
               std::string(size_t(kWidth - filled), ' ').c_str(), int(fraction * 100 + 0.5));
  std::fflush(out_);
}

}  // namespace tauview::cli
