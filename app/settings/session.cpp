// [SECTION] JSON
// [SECTION] Files
#include "session.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "error.h"
#include "json.h"
#include "io/paraview_tf.h"

namespace tauview {

namespace fs = std::filesystem;

// [SECTION] JSON

namespace {

struct Reader {
  const Json& j;
  const std::string& what;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw Error(what + ": \"" + key + "\" " + problem);
  }
  double number(const Json& v, const std::string& key) const {
    if (!v.is_number() || !std::isfinite(v.as_number())) fail(key, "must be a finite number");
    return v.as_number();
  }
  std::vector<double> numbers(const Json& v, const std::string& key, size_t n) const {
    if (!v.is_array() || v.items().size() != n) fail(key, "must be an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const Json& x : v.items()) out.push_back(number(x, key));
    return out;
  }
  std::string string(const Json& v, const std::string& key) const {
    if (!v.is_string()) fail(key, "must be a string");
    return v.as_string();
  }
  bool boolean(const Json& v, const std::string& key) const {
    if (!v.is_bool()) fail(key, "must be true or false");
    return v.as_bool();
  }
};

std::string resolve(const std::string& p, const std::string& base_dir) {
  if (p.rfind("builtin:", 0) == 0 || base_dir.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

}  // namespace

namespace {

// Exact decimal forms (%.17g) so that a written file reads back to the same settings.
std::string exact(double v) {
  // The shortest of 15-17 significant digits that reads back as v ("0.1", not 0.10000000000000001).
  char buf[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

void read_raw(const Reader& r, const Json& raw, RawOptions& out) {
  const std::string& what = r.what;
  if (!raw.is_object()) r.fail("raw", "must be an object");
  if (const Json* d = raw.find("dims")) {
    auto v = r.numbers(*d, "raw.dims", 3);
    std::array<int64_t, 3> dims{};
    for (size_t i = 0; i < 3; ++i) {
      if (v[i] != std::floor(v[i]) || v[i] < 1 || v[i] > double(1 << 20)) r.fail("raw.dims", "must be positive whole numbers");
      dims[i] = int64_t(v[i]);
    }
    out.dims = dims;
  }
  if (const Json* t = raw.find("type")) {
    try {
      out.type = parse_sample_type(r.string(*t, "raw.type"));
    } catch (const Error& e) {
      throw Error(what + ": \"raw.type\": " + e.what());
    }
  }
  if (const Json* e = raw.find("endian")) {
    std::string v = r.string(*e, "raw.endian");
    if (v != "little" && v != "big") r.fail("raw.endian", "must be \"little\" or \"big\"");
    out.big_endian = v == "big";
  }
  if (const Json* sp = raw.find("spacing"); sp && !sp->is_null()) {
    auto v = r.numbers(*sp, "raw.spacing", 3);
    for (double x : v)
      if (!(x > 0)) r.fail("raw.spacing", "must be positive");
    out.spacing = Vec3{v[0], v[1], v[2]};
  }
}

void read_camera(const Reader& r, const Json& cam, CameraSettings& c) {
  if (!cam.is_object()) r.fail("camera", "must be an object");
  OrbitParams& o = c.orbit;
  if (const Json* q = cam.find("orientation"); q && !q->is_null()) {
    auto v = r.numbers(*q, "camera.orientation", 4);
    double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (!(n > 1e-6)) r.fail("camera.orientation", "must be a non-zero quaternion [w, x, y, z]");
    // A written unit quaternion reads back unchanged (camera_for normalises it again anyway).
    c.orientation = std::abs(n - 1) < 1e-9 ? std::array<double, 4>{v[0], v[1], v[2], v[3]}
                           : std::array<double, 4>{v[0] / n, v[1] / n, v[2] / n, v[3] / n};
  }
  if (const Json* v = cam.find("azimuth")) o.azimuth_deg = r.number(*v, "camera.azimuth");
  if (const Json* v = cam.find("elevation")) o.elevation_deg = r.number(*v, "camera.elevation");
  if (const Json* z = cam.find("zoom")) {
    o.zoom = r.number(*z, "camera.zoom");
    if (!(o.zoom > 0) || o.zoom > 1e6) r.fail("camera.zoom", "must be positive");
  }
  if (const Json* f = cam.find("fov")) {
    o.fov_deg = r.number(*f, "camera.fov");
    if (!(o.fov_deg > 0 && o.fov_deg < 180)) r.fail("camera.fov", "must be between 0 and 180 degrees");
  }
  if (const Json* v = cam.find("ortho")) o.ortho = r.boolean(*v, "camera.ortho");
  if (const Json* p = cam.find("pan")) {
    auto v = r.numbers(*p, "camera.pan", 2);
    o.pan_x = v[0], o.pan_y = v[1];
  }
}

void read_shading(const Reader& r, const Json& sh, Shading& l) {
  if (!sh.is_object()) r.fail("shading", "must be an object");
  if (const Json* o = sh.find("on")) l.on = r.boolean(*o, "shading.on");
  if (const Json* v = sh.find("ambient")) l.ambient = r.number(*v, "shading.ambient");
  if (const Json* v = sh.find("diffuse")) l.diffuse = r.number(*v, "shading.diffuse");
  if (const Json* v = sh.find("specular")) l.specular = r.number(*v, "shading.specular");
  if (const Json* v = sh.find("specular_power")) l.specular_power = r.number(*v, "shading.specular_power");
  try {
    if (const Json* v = sh.find("light")) parse_light(r.string(*v, "shading.light"), l);
    if (const Json* v = sh.find("segments")) l.segments = parse_segment_lighting(r.string(*v, "shading.segments"));
    if (const Json* v = sh.find("gradient_opacity")) parse_gradient_opacity(r.string(*v, "shading.gradient_opacity"), l);
    validate(l);
  } catch (const Error& e) {
    throw Error(r.what + ": \"shading\": " + e.what());
  }
}

template <class Parse>
auto named(const Reader& r, const Json& v, const std::string& key, Parse parse) {
  try {
    return parse(r.string(v, key));
  } catch (const Error& e) {
    throw Error(r.what + ": \"" + key + "\": " + e.what());
  }
}

}  // namespace

Settings settings_from_json(const Json& j, const std::string& what, const std::string& base_dir) {
  if (!j.is_object()) throw Error(what + ": a session must be a JSON object");
  Reader r{j, what};
  Settings s;
  const Json* vol = j.find("volume");
  if (!vol) throw Error(what + ": missing \"volume\"");
  s.volume = r.string(*vol, "volume");
  if (s.volume.empty()) r.fail("volume", "is empty");
  s.volume = resolve(s.volume, base_dir);

  if (const Json* raw = j.find("raw"); raw && !raw->is_null()) read_raw(r, *raw, s.raw);

  if (const Json* tf = j.find("tf"); tf && !tf->is_null()) {
    if (tf->is_string()) {
      std::string p = resolve(tf->as_string(), base_dir);
      // A device or a huge file named here would make the read hang or exhaust memory: refused
      // now, though the file is read with the volume (settings.h).
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) throw Error(what + ": \"tf\": " + p + ": cannot open (not a regular file)");
      if (fs::file_size(p, ec) > (64u << 20)) throw Error(what + ": \"tf\": " + p + " is too large for a TF file");
      s.tf_path = p;
    } else if (is_paraview_preset(*tf)) {
      s.tf = tf_from_paraview(paraview_presets_from_json(*tf, what + ": \"tf\"").front(), what + ": \"tf\"");
    } else {
      s.tf = tf_from_json(*tf, what + ": \"tf\"");
    }
  }

  if (const Json* cam = j.find("camera"); cam && !cam->is_null()) read_camera(r, *cam, s.camera);

  SceneSettings& sc = s.scene;
  // Files without a "method" were written for preint, the default before preint-full.
  sc.method = Method::preint;
  if (const Json* m = j.find("method")) sc.method = named(r, *m, "method", parse_method);
  if (const Json* st = j.find("step")) {
    sc.step = r.number(*st, "step");
    if (!(sc.step >= 1e-3 && sc.step <= 1e3)) r.fail("step", "must be between 0.001 and 1000");
  }
  if (const Json* t = j.find("threshold"); t && !t->is_null()) sc.threshold = r.number(*t, "threshold");
  if (const Json* w = j.find("window"); w && !w->is_null()) {
    auto v = r.numbers(*w, "window", 2);
    if (!(v[1] > v[0])) r.fail("window", "must be [lo, hi] with lo below hi");
    sc.window = DataWindow{v[0], v[1]};
  }
  if (const Json* t = j.find("table_size")) {
    double v = r.number(*t, "table_size");
    if (v != 256 && v != 1024 && v != 4096) r.fail("table_size", "must be 256, 1024 or 4096");
    sc.table_size = int(v);
  }

  EngineSettings& en = s.engine;
  if (const Json* e = j.find("ert")) {
    double v = r.number(*e, "ert");
    if (!(v >= 0 && v < 1)) r.fail("ert", "must be in [0, 1)");
    en.ert = float(v);
  }
  if (const Json* e = j.find("ess")) en.ess = r.boolean(*e, "ess");
  if (const Json* t = j.find("threads")) {
    double v = r.number(*t, "threads");
    if (v != std::floor(v) || v < 0 || v > 1024) r.fail("threads", "must be a whole number from 0 (all cores) to 1024");
    en.threads = int(v);
  }
  if (const Json* i = j.find("isa")) en.isa = named(r, *i, "isa", parse_isa);
  if (const Json* l = j.find("layout"); l && !l->is_null()) en.layout = named(r, *l, "layout", parse_layout);

  if (const Json* sh = j.find("shading"); sh && !sh->is_null()) read_shading(r, *sh, s.shading);
  if (const Json* f = j.find("target_fps")) {
    s.target_fps = r.number(*f, "target_fps");
    if (s.target_fps != 15 && s.target_fps != 30 && s.target_fps != 60) r.fail("target_fps", "must be 15, 30 or 60");
  }
  return s;
}

Json shading_to_json(const Shading& l) {
  Json sh = Json::object();
  sh.set("on", Json::boolean(l.on));
  sh.set("ambient", Json::number(l.ambient));
  sh.set("diffuse", Json::number(l.diffuse));
  sh.set("specular", Json::number(l.specular));
  sh.set("specular_power", Json::number(l.specular_power));
  sh.set("light", Json::string(l.headlight ? std::string("head")
                                             : "fixed:" + exact(l.light_azimuth) + "," + exact(l.light_elevation)));
  sh.set("segments", Json::string(segment_lighting_name(l.segments)));
  sh.set("gradient_opacity", Json::string(l.gradient_opacity ? exact(l.gradient_lo) + "," + exact(l.gradient_hi)
                                                             : std::string("off")));
  return sh;
}

Json settings_to_json(const Settings& s) {
  auto numbers = [](std::initializer_list<double> v) {
    Json a = Json::array();
    for (double x : v) a.push(Json::number(x));
    return a;
  };
  Json j = Json::object();
  j.set("volume", Json::string(s.volume));
  Json raw = Json::object();
  if (s.raw.dims) raw.set("dims", numbers({double((*s.raw.dims)[0]), double((*s.raw.dims)[1]), double((*s.raw.dims)[2])}));
  raw.set("type", Json::string(sample_type_name(s.raw.type)));
  raw.set("endian", Json::string(s.raw.big_endian ? "big" : "little"));
  if (s.raw.spacing) raw.set("spacing", numbers({s.raw.spacing->x, s.raw.spacing->y, s.raw.spacing->z}));
  j.set("raw", std::move(raw));
  if (s.tf_path) j.set("tf", Json::string(*s.tf_path));
  else if (s.tf) j.set("tf", tf_to_json(*s.tf));

  const OrbitParams& o = s.camera.orbit;
  Json cam = Json::object();
  if (s.camera.orientation) {
    const auto& q = *s.camera.orientation;
    cam.set("orientation", numbers({q[0], q[1], q[2], q[3]}));
  }
  cam.set("azimuth", Json::number(o.azimuth_deg));
  cam.set("elevation", Json::number(o.elevation_deg));
  cam.set("zoom", Json::number(o.zoom));
  cam.set("fov", Json::number(o.fov_deg));
  cam.set("ortho", Json::boolean(o.ortho));
  cam.set("pan", numbers({o.pan_x, o.pan_y}));
  j.set("camera", std::move(cam));

  const SceneSettings& sc = s.scene;
  j.set("method", Json::string(method_name(sc.method)));
  j.set("step", Json::number(sc.step));
  j.set("threshold", sc.threshold ? Json::number(*sc.threshold) : Json());
  j.set("window", sc.window ? numbers({sc.window->lo, sc.window->hi}) : Json());
  j.set("table_size", Json::number(sc.table_size));

  const EngineSettings& en = s.engine;
  j.set("ert", Json::number(double(en.ert)));
  j.set("ess", Json::boolean(en.ess));
  j.set("threads", Json::number(en.threads));
  j.set("isa", Json::string(isa_name(en.isa)));
  j.set("layout", en.layout ? Json::string(layout_name(*en.layout)) : Json());

  j.set("shading", shading_to_json(s.shading));
  j.set("target_fps", Json::number(s.target_fps));
  return j;
}

// [SECTION] Files

Settings load_session(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  return settings_from_json(Json::parse(read_text_file(path), path), path, dir.empty() ? fs::path(".").string() : dir.string());
}

void save_session(const Settings& s, const std::string& path) {
  Settings out = s;
  // Store the volume (and a TF file) relative to the session's folder when it lies inside it, so
  // that a folder holding both can be moved.
  std::error_code ec;
  const fs::path dir =
      fs::absolute(fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path(), ec)
          .lexically_normal();
  auto relative = [&](std::string& p) {
    if (ec || p.empty() || p.rfind("builtin:", 0) == 0) return;
    std::error_code e;
    const fs::path abs = fs::absolute(p, e).lexically_normal();
    if (e) return;
    const fs::path rel = abs.lexically_relative(dir);
    p = !rel.empty() && rel.native().rfind("..", 0) != 0 ? rel.string() : abs.string();
  };
  relative(out.volume);
  if (out.tf_path) relative(*out.tf_path);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw Error(path + ": cannot write file");
    f << settings_to_json(out).dump() << "\n";
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw Error(path + ": write error");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot write file: " + ec.message());
  }
}

}  // namespace tauview
