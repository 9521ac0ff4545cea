// [SECTION] Camera as a quaternion
// [SECTION] JSON
// [SECTION] Files
#include "session.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "error.h"
#include "json.h"
#include "io/paraview_tf.h"

namespace tauview {

namespace fs = std::filesystem;

// [SECTION] Camera as a quaternion

namespace {

constexpr double kPi = 3.14159265358979323846;

// Rotation matrix with columns c0, c1, c2 to a unit quaternion (w, x, y, z); Shepperd's method
// picks the largest of the four squared components for stability.
std::array<double, 4> quat_from_columns(Vec3 c0, Vec3 c1, Vec3 c2) {
  double m00 = c0.x, m10 = c0.y, m20 = c0.z, m01 = c1.x, m11 = c1.y, m21 = c1.z, m02 = c2.x, m12 = c2.y, m22 = c2.z;
  double tr = m00 + m11 + m22;
  std::array<double, 4> q{};
  if (tr > 0) {
    double s = 2 * std::sqrt(tr + 1);
    q = {0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s};
  } else if (m00 > m11 && m00 > m22) {
    double s = 2 * std::sqrt(1 + m00 - m11 - m22);
    q = {(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s};
  } else if (m11 > m22) {
    double s = 2 * std::sqrt(1 + m11 - m00 - m22);
    q = {(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s};
  } else {
    double s = 2 * std::sqrt(1 + m22 - m00 - m11);
    q = {(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s};
  }
  if (q[0] < 0) q = {-q[0], -q[1], -q[2], -q[3]};  // one canonical sign
  return q;
}

}  // namespace

ViewState view_from_orbit(const OrbitParams& p) {
  double az = p.azimuth_deg * kPi / 180.0, el = p.elevation_deg * kPi / 180.0;
  // The same frame orbit_camera builds.
  Vec3 back{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
  Vec3 right{std::cos(az), 0, -std::sin(az)};
  Vec3 up = cross(back, right);
  ViewState v;
  v.orientation = quat_from_columns(right, up, back);
  v.zoom = p.zoom, v.fov_deg = p.fov_deg, v.ortho = p.ortho, v.pan_x = p.pan_x, v.pan_y = p.pan_y;
  return v;
}

Camera camera_from_view(const ViewState& v, double radius) {
  auto q = v.orientation;
  double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 0) || !std::isfinite(n)) q = {1, 0, 0, 0}, n = 1;
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  Vec3 right{1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
  Vec3 up{2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
  Vec3 back{2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
  return framed_camera(right, up, back, v.zoom, v.fov_deg, v.ortho, v.pan_x, v.pan_y, radius);
}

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

Session session_from_json(const Json& j, const std::string& what, const std::string& base_dir) {
  if (!j.is_object()) throw Error(what + ": a session must be a JSON object");
  Reader r{j, what};
  Session s;
  const Json* vol = j.find("volume");
  if (!vol) throw Error(what + ": missing \"volume\"");
  s.volume = r.string(*vol, "volume");
  if (s.volume.empty()) r.fail("volume", "is empty");
  s.volume = resolve(s.volume, base_dir);

  if (const Json* raw = j.find("raw"); raw && !raw->is_null()) {
    if (!raw->is_object()) r.fail("raw", "must be an object");
    if (const Json* d = raw->find("dims")) {
      auto v = r.numbers(*d, "raw.dims", 3);
      std::array<int64_t, 3> dims{};
      for (size_t i = 0; i < 3; ++i) {
        if (v[i] != std::floor(v[i]) || v[i] < 1 || v[i] > double(1 << 20)) r.fail("raw.dims", "must be positive whole numbers");
        dims[i] = int64_t(v[i]);
      }
      s.raw.dims = dims;
    }
    if (const Json* t = raw->find("type")) {
      try {
        s.raw.type = parse_sample_type(r.string(*t, "raw.type"));
      } catch (const Error& e) {
        throw Error(what + ": \"raw.type\": " + e.what());
      }
    }
    if (const Json* e = raw->find("endian")) {
      std::string v = r.string(*e, "raw.endian");
      if (v != "little" && v != "big") r.fail("raw.endian", "must be \"little\" or \"big\"");
      s.raw.big_endian = v == "big";
    }
    if (const Json* sp = raw->find("spacing"); sp && !sp->is_null()) {
      auto v = r.numbers(*sp, "raw.spacing", 3);
      for (double x : v)
        if (!(x > 0)) r.fail("raw.spacing", "must be positive");
      s.raw.spacing = Vec3{v[0], v[1], v[2]};
    }
  }

  if (const Json* tf = j.find("tf"); tf && !tf->is_null()) {
    if (tf->is_string()) {
      std::string p = resolve(tf->as_string(), base_dir);
      // A device or a huge file named here would make the read hang or exhaust memory.
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) throw Error(what + ": \"tf\": " + p + ": cannot open (not a regular file)");
      if (fs::file_size(p, ec) > (64u << 20)) throw Error(what + ": \"tf\": " + p + " is too large for a TF file");
      s.tf = load_any_tf(p);
    } else if (is_paraview_preset(*tf)) {
      s.tf = tf_from_paraview(paraview_presets_from_json(*tf, what + ": \"tf\"").front(), what + ": \"tf\"");
    } else {
      s.tf = tf_from_json(*tf, what + ": \"tf\"");
    }
  }

  if (const Json* cam = j.find("camera"); cam && !cam->is_null()) {
    if (!cam->is_object()) r.fail("camera", "must be an object");
    if (const Json* o = cam->find("orientation")) {
      auto q = r.numbers(*o, "camera.orientation", 4);
      double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(n > 1e-6)) r.fail("camera.orientation", "must be a non-zero quaternion [w, x, y, z]");
      s.view.orientation = {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
    }
    if (const Json* z = cam->find("zoom")) {
      s.view.zoom = r.number(*z, "camera.zoom");
      if (!(s.view.zoom > 0) || s.view.zoom > 1e6) r.fail("camera.zoom", "must be positive");
    }
    if (const Json* f = cam->find("fov")) {
      s.view.fov_deg = r.number(*f, "camera.fov");
      if (!(s.view.fov_deg > 0 && s.view.fov_deg < 180)) r.fail("camera.fov", "must be between 0 and 180 degrees");
    }
    if (const Json* o = cam->find("ortho")) s.view.ortho = r.boolean(*o, "camera.ortho");
    if (const Json* p = cam->find("pan")) {
      auto v = r.numbers(*p, "camera.pan", 2);
      s.view.pan_x = v[0], s.view.pan_y = v[1];
    }
  }

  if (const Json* m = j.find("method")) {
    try {
      s.method = parse_method(r.string(*m, "method"));
    } catch (const Error& e) {
      throw Error(what + ": \"method\": " + e.what());
    }
  }
  if (const Json* st = j.find("step")) {
    s.step = r.number(*st, "step");
    if (!(s.step >= 1e-3 && s.step <= 1e3)) r.fail("step", "must be between 0.001 and 1000");
  }
  if (const Json* t = j.find("threshold"); t && !t->is_null()) s.threshold = r.number(*t, "threshold");
  if (const Json* e = j.find("ert")) {
    double v = r.number(*e, "ert");
    if (!(v >= 0 && v < 1)) r.fail("ert", "must be in [0, 1)");
    s.ert = float(v);
  }
  if (const Json* e = j.find("ess")) s.ess = r.boolean(*e, "ess");
  if (const Json* w = j.find("window"); w && !w->is_null()) {
    auto v = r.numbers(*w, "window", 2);
    if (!(v[1] > v[0])) r.fail("window", "must be [lo, hi] with lo below hi");
    s.window = DataWindow{v[0], v[1]};
  }
  if (const Json* t = j.find("table_size")) {
    double v = r.number(*t, "table_size");
    if (v != 256 && v != 1024 && v != 4096) r.fail("table_size", "must be 256, 1024 or 4096");
    s.table_size = int(v);
  }
  if (const Json* sh = j.find("shading"); sh && !sh->is_null()) {
    if (!sh->is_object()) r.fail("shading", "must be an object");
    Shading& l = s.shading;
    if (const Json* o = sh->find("on")) l.on = r.boolean(*o, "shading.on");
    if (const Json* v = sh->find("ambient")) l.ambient = r.number(*v, "shading.ambient");
    if (const Json* v = sh->find("diffuse")) l.diffuse = r.number(*v, "shading.diffuse");
    if (const Json* v = sh->find("specular")) l.specular = r.number(*v, "shading.specular");
    if (const Json* v = sh->find("specular_power")) l.specular_power = r.number(*v, "shading.specular_power");
    try {
      if (const Json* v = sh->find("light")) parse_light(r.string(*v, "shading.light"), l);
      if (const Json* v = sh->find("segments")) l.segments = parse_segment_lighting(r.string(*v, "shading.segments"));
      validate(l);
    } catch (const Error& e) {
      throw Error(what + ": \"shading\": " + e.what());
    }
  }
  return s;
}

Json session_to_json(const Session& s) {
  Json j = Json::object();
  j.set("volume", Json::string(s.volume));
  Json raw = Json::object();
  if (s.raw.dims) {
    Json d = Json::array();
    for (auto x : *s.raw.dims) d.push(Json::number(double(x)));
    raw.set("dims", std::move(d));
  }
  raw.set("type", Json::string(sample_type_name(s.raw.type)));
  raw.set("endian", Json::string(s.raw.big_endian ? "big" : "little"));
  if (s.raw.spacing) {
    Json sp = Json::array();
    for (int i = 0; i < 3; ++i) sp.push(Json::number((*s.raw.spacing)[i]));
    raw.set("spacing", std::move(sp));
  }
  j.set("raw", std::move(raw));
  if (s.tf) j.set("tf", tf_to_json(*s.tf));
  Json cam = Json::object();
  Json q = Json::array();
  for (double x : s.view.orientation) q.push(Json::number(x));
  cam.set("orientation", std::move(q));
  cam.set("zoom", Json::number(s.view.zoom));
  cam.set("fov", Json::number(s.view.fov_deg));
  cam.set("ortho", Json::boolean(s.view.ortho));
  Json pan = Json::array();
  pan.push(Json::number(s.view.pan_x));
  pan.push(Json::number(s.view.pan_y));
  cam.set("pan", std::move(pan));
  j.set("camera", std::move(cam));
  j.set("method", Json::string(method_name(s.method)));
  j.set("step", Json::number(s.step));
  j.set("threshold", s.threshold ? Json::number(*s.threshold) : Json());
  j.set("ert", Json::number(double(s.ert)));
  j.set("ess", Json::boolean(s.ess));
  if (s.window) {
    Json w = Json::array();
    w.push(Json::number(s.window->lo));
    w.push(Json::number(s.window->hi));
    j.set("window", std::move(w));
  } else {
    j.set("window", Json());
  }
  j.set("table_size", Json::number(s.table_size));
  Json sh = Json::object();
  sh.set("on", Json::boolean(s.shading.on));
  sh.set("ambient", Json::number(s.shading.ambient));
  sh.set("diffuse", Json::number(s.shading.diffuse));
  sh.set("specular", Json::number(s.shading.specular));
  sh.set("specular_power", Json::number(s.shading.specular_power));
  sh.set("light", Json::string(light_name(s.shading)));
  sh.set("segments", Json::string(segment_lighting_name(s.shading.segments)));
  j.set("shading", std::move(sh));
  return j;
}

// [SECTION] Files

Session load_session(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  return session_from_json(Json::parse(read_text_file(path), path), path, dir.empty() ? fs::path(".").string() : dir.string());
}

void save_session(const Session& s, const std::string& path) {
  Session out = s;
  // Store the volume relative to the session's folder when it lies inside it, so that a folder
  // holding both can be moved.
  if (out.volume.rfind("builtin:", 0) != 0 && !out.volume.empty()) {
    std::error_code ec;
    fs::path vol = fs::absolute(out.volume, ec).lexically_normal();
    fs::path dir = fs::absolute(fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path(), ec)
                       .lexically_normal();
    fs::path rel = vol.lexically_relative(dir);
    if (!ec && !rel.empty() && rel.native().rfind("..", 0) != 0) out.volume = rel.string();
    else if (!ec) out.volume = vol.string();
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw Error(path + ": cannot write file");
    f << session_to_json(out).dump() << "\n";
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw Error(path + ": write error");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot write file: " + ec.message());
  }
}

}  // namespace tauview
