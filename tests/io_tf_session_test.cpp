// ParaView preset interchange and session files.
// [SECTION] ParaView: the piecewise function's known answers
// [SECTION] ParaView: import, export, round trip
// [SECTION] ParaView: bad presets
// [SECTION] Sessions: camera quaternions
// [SECTION] Sessions: JSON and files
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io/paraview_tf.h"
#include "session.h"
#include "io_test_util.h"
#include "json.h"
#include "volume.h"

namespace tauview {
namespace {

using namespace iotest;

// [SECTION] ParaView: the piecewise function's known answers

ParaViewPreset segment(double midpoint, double sharpness) {
  ParaViewPreset p;
  p.rgb_points = {{0, 0, 0, 0}, {10, 1, 1, 1}};
  p.points = {{0, 0.2, midpoint, sharpness}, {10, 0.8, 0.5, 0}};
  return p;
}

TEST(ParaViewCurve, LinearMidpointAndStep) {
  ParaViewPreset lin = segment(0.5, 0);
  EXPECT_NEAR(lin.opacity(2.5), 0.35, 1e-12);
  EXPECT_NEAR(lin.opacity(5), 0.5, 1e-12);
  EXPECT_EQ(lin.opacity(-3), 0.2);  // constant beyond the ends
  EXPECT_EQ(lin.opacity(30), 0.8);
  // The midpoint is where the curve reaches the average of its two ends.
  ParaViewPreset early = segment(0.25, 0);
  EXPECT_NEAR(early.opacity(2.5), 0.5, 1e-12);
  EXPECT_NEAR(early.opacity(1.25), 0.35, 1e-12);
  for (double sharp : {0.3, 0.7}) EXPECT_NEAR(segment(0.25, sharp).opacity(2.5), 0.5, 1e-9);
  // Sharpness 1: a step at the midpoint.
  ParaViewPreset step = segment(0.25, 1);
  EXPECT_EQ(step.opacity(2.49), 0.2);
  EXPECT_EQ(step.opacity(2.51), 0.8);
  // Sharper curves stay closer to their ends away from the midpoint, and never overshoot.
  EXPECT_LT(segment(0.5, 0.8).opacity(2), segment(0.5, 0).opacity(2));
  for (double x = 0; x <= 10; x += 0.1) {
    double o = segment(0.3, 0.6).opacity(x);
    EXPECT_GE(o, 0.2);
    EXPECT_LE(o, 0.8);
  }
}

TEST(ParaViewCurve, ColourSpaces) {
  ParaViewPreset p;
  p.rgb_points = {{0, 0.23137254902, 0.298039215686, 0.752941176471}, {1, 0.705882352941, 0.0156862745098, 0.149019607843}};
  p.color_space = "RGB";
  auto c = p.color(0.5);
  EXPECT_NEAR(c[0], (0.23137254902 + 0.705882352941) / 2, 1e-12);
  // Diverging (Moreland): two saturated ends pass through a near-white, unsaturated middle.
  p.color_space = "Diverging";
  c = p.color(0.5);
  EXPECT_GT(std::min({c[0], c[1], c[2]}), 0.8) << c[0] << " " << c[1] << " " << c[2];
  EXPECT_NEAR(c[0], c[2], 0.08);
  auto e = p.color(0.0);
  EXPECT_NEAR(e[2], 0.752941176471, 1e-3);
  // HSV goes the short way round: red to magenta passes magenta-red, not green.
  p.color_space = "HSV";
  p.rgb_points = {{0, 1, 0, 0}, {1, 1, 0, 1}};
  c = p.color(0.5);
  EXPECT_NEAR(c[0], 1, 1e-9);
  EXPECT_NEAR(c[1], 0, 1e-9);
  EXPECT_NEAR(c[2], 0.5, 1e-9);
  p.color_space = "Step";
  EXPECT_EQ(p.color(0.99)[2], 0);
  EXPECT_EQ(p.color(1.0)[2], 1);
}

// [SECTION] ParaView: import, export, round trip

// Written by hand from ParaView's documented preset format (the list its preset dialog exports).
const char* kPreset = R"([
  {
    "ColorSpace" : "Diverging",
    "Name" : "hand written",
    "NanColor" : [1, 1, 0],
    "Points" : [ -1000, 0, 0.5, 0,
                 200, 0.05, 0.3, 0.4,
                 800, 0.6, 0.5, 1,
                 3000, 1, 0.5, 0 ],
    "RGBPoints" : [ -1000, 0.23, 0.3, 0.75,
                    500, 0.86, 0.86, 0.86,
                    3000, 0.7, 0.02, 0.15 ]
  }
])";

TEST(ParaViewImport, SampledCurveMatchesParaViewEverywhere) {
  auto presets = parse_paraview_presets(kPreset, "hand.json");
  ASSERT_EQ(presets.size(), 1u);
  const ParaViewPreset& p = presets[0];
  EXPECT_EQ(p.name, "hand written");
  EXPECT_EQ(p.color_space, "Diverging");
  TransferFunction tf = tf_from_paraview(p, "hand.json");
  EXPECT_EQ(tf.unit_distance, 1.0);
  for (double x = -1200; x <= 3200; x += 0.37) {
    double want = std::min(p.opacity(x), kParaViewMaxOpacity);
    // Away from the step at 200 + 0.5 * 600 = 500 (sharpness 1 there), within 0.001.
    if (std::abs(x - 500) > 1e-2) {
      ASSERT_NEAR(opacity_from_tau(tf.tau(x), 1.0), want, 1.1e-3) << "x = " << x;
    }
    auto c = tf.rgb(x), w = p.color(x);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(c[size_t(k)], w[size_t(k)], 2.5e-3) << "x = " << x << " channel " << k;
  }
  EXPECT_NEAR(opacity_from_tau(tf.tau(3000), 1.0), kParaViewMaxOpacity, 1e-9);  // opacity 1 -> 0.999
}

TEST(ParaViewImport, ExportThenImportRoundTrips) {
  TransferFunction ours;
  ours.opacity = {{0, 0}, {40, 0.02}, {90, 0.6}, {255, 0.3}};
  ours.color = {{0, 0, 0, 1}, {128, 1, 1, 1}, {255, 1, 0, 0}};
  TempDir d;
  std::string p = d.name("pv.json");
  save_paraview_tf(ours, "ours", p);
  Json j = Json::parse(read_text_file(p), p);
  ASSERT_TRUE(is_paraview_preset(j));
  ASSERT_TRUE(j.is_array());
  EXPECT_EQ(j.items()[0].find("ColorSpace")->as_string(), "RGB");
  EXPECT_EQ(j.items()[0].find("RGBPoints")->items().size(), 12u);
  EXPECT_EQ(j.items()[0].find("Points")->items().size() % 4, 0u);
  TransferFunction back = load_any_tf(p);
  for (double s = -10; s <= 270; s += 0.5) {
    ASSERT_NEAR(opacity_from_tau(back.tau(s), 1), opacity_from_tau(ours.tau(s), 1), 2.1e-3) << s;
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(back.rgb(s)[size_t(k)], ours.rgb(s)[size_t(k)], 1e-12) << s;
  }
  // And the hand-written preset survives import -> export -> import.
  TempDir e;
  std::string q = e.file("hand.json", kPreset);
  TransferFunction a = load_any_tf(q);
  std::string r = e.name("again.json");
  save_paraview_tf(a, "again", r);
  TransferFunction b = load_any_tf(r);
  for (double s = -1100; s <= 3100; s += 1.3) {
    if (std::abs(s - 500) < 1) continue;
    ASSERT_NEAR(opacity_from_tau(b.tau(s), 1), opacity_from_tau(a.tau(s), 1), 2.1e-3) << s;
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(b.rgb(s)[size_t(k)], a.rgb(s)[size_t(k)], 1e-9) << s;
  }
}

TEST(ParaViewImport, LoadAnyTfTellsTheKindsApartAndStretchesNormalisedPresets) {
  TempDir d;
  std::string ours = d.file("ours.json", R"({"opacity": [[0, 0], [255, 0.5]], "color": [[0, 1, 0, 0], [255, 0, 0, 1]]})");
  EXPECT_EQ(load_any_tf(ours).opacity.size(), 2u);
  std::string unit = d.file("unit.json", R"([{"Name": "u", "ColorSpace": "RGB", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1],
                                            "Points": [0, 0, 0.5, 0, 1, 0.5, 0.5, 0]}])");
  Volume v = make_ramp_x({8, 2, 2}, 100, 300, true);
  TransferFunction t = load_any_tf(unit, &v);
  ValueRange r = value_range(v);
  EXPECT_NEAR(t.color.front().s, r.min, 1e-9);
  EXPECT_NEAR(t.color.back().s, r.max, 1e-9);
  EXPECT_NEAR(load_any_tf(unit).color.back().s, 1.0, 1e-12);  // no volume: as written
  // A colour map without opacity gets ParaView's default ramp 0 -> 1.
  std::string cmap = d.file("cmap.json", R"({"Name": "c", "RGBPoints": [0, 0, 0, 0, 10, 1, 1, 1]})");
  TransferFunction c = load_any_tf(cmap);
  EXPECT_NEAR(opacity_from_tau(c.tau(5), 1), 0.5, 1.1e-3);
}

// [SECTION] ParaView: bad presets

TEST(ParaViewImport, BadPresetsAreOneLineErrors) {
  auto m = [](const std::string& text) { return message([&] { tf_from_paraview(parse_paraview_presets(text, "p.json").front(), "p.json"); }); };
  EXPECT_TRUE(contains(m("[]"), "empty")) << m("[]");
  EXPECT_TRUE(contains(m(R"([{"Name": "x", "RGBPoints": []}])"), "\"RGBPoints\" is empty"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0]}])"), "not a multiple of 4"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [1, 0, 0, 0, 0, 1, 1, 1]}])"), "is before"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0, 0, 0, 1, 1, 1]}])"), "duplicates"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0, 2]}])"), "outside [0, 1]"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0, 0], "Points": [0, 1.5, 0.5, 0]}])"), "opacity outside"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0, 0], "Points": [0, 0.5, 1.5, 0]}])"), "midpoint"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0, 0], "Points": [0, 0.5, 0.5, -1]}])"), "sharpness"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0, "a"]}])"), "not a finite number"));
  EXPECT_TRUE(contains(m(R"([{"ColorSpace": "XYZ", "RGBPoints": [0, 0, 0, 0]}])"), "unknown ColorSpace"));
  EXPECT_TRUE(contains(m(R"([{"IndexedColors": [1, 0, 0]}])"), "indexed"));
  EXPECT_TRUE(contains(m(R"([{"RGBPoints": [0, 0, 0, 0)"), "JSON syntax error"));
  EXPECT_TRUE(contains(m(R"([{"Name": "x", "RGBPoints": [0, 0, 0, 0, 1, 1]}])"), "preset \"x\""));
}

// [SECTION] Sessions: camera quaternions

void expect_same_camera(const Camera& a, const Camera& b) {
  for (auto [u, v] : {std::pair{a.position, b.position}, {a.forward, b.forward}, {a.right, b.right}, {a.up, b.up}})
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(u[k], v[k], 1e-9);
  EXPECT_EQ(a.ortho, b.ortho);
  EXPECT_NEAR(a.half_extent, b.half_extent, 1e-12);
}

TEST(SessionCamera, QuaternionAgreesWithOrbitCamera) {
  for (double az : {0.0, 30.0, 135.0, -170.0, 180.0})
    for (double el : {0.0, 20.0, -45.0, 89.0, -89.0})
      for (bool ortho : {false, true}) {
        SCOPED_TRACE(std::to_string(az) + " " + std::to_string(el));
        OrbitParams p;
        p.azimuth_deg = az, p.elevation_deg = el, p.zoom = 1.7, p.fov_deg = 40, p.ortho = ortho, p.pan_x = 0.1,
        p.pan_y = -0.2;
        CameraSettings c;
        c.orbit = p;
        c.orientation = orientation_of_orbit(az, el);
        double n = 0;
        for (double q : *c.orientation) n += q * q;
        EXPECT_NEAR(n, 1, 1e-12);
        expect_same_camera(camera_for(c, 37.5), orbit_camera(p, 37.5));
      }
  CameraSettings id;
  id.orientation = std::array<double, 4>{1, 0, 0, 0};
  expect_same_camera(camera_for(id, 2), orbit_camera(OrbitParams{}, 2));
}

// [SECTION] Sessions: JSON and files

TEST(SessionFile, SaveLoadRoundTripWithRelativeVolume) {
  TempDir d;
  Settings s;
  s.volume = d.name("data/ct.nrrd");
  s.raw.dims = std::array<int64_t, 3>{64, 32, 16};
  s.raw.type = SampleType::i16;
  s.raw.big_endian = true;
  s.raw.spacing = Vec3{0.5, 0.5, 2};
  s.tf = TransferFunction{};
  s.tf->opacity = {{-1000, 0}, {400, 0.3}};
  s.tf->color = {{-1000, 0, 0, 0}, {400, 1, 0.9, 0.8}};
  OrbitParams o;
  o.azimuth_deg = 40, o.elevation_deg = -10, o.zoom = 2;
  s.camera.orbit = o;
  s.camera.orientation = orientation_of_orbit(40, -10);
  s.scene.method = Method::preint_exact;
  s.scene.step = 0.25;
  s.scene.threshold = 12.5;
  s.engine.ert = 0.01f;
  s.engine.ess = false;
  s.scene.window = DataWindow{-200, 1200};
  s.scene.table_size = 4096;
  std::string p = d.name("view.json");
  save_session(s, p);
  Json j = Json::parse(read_text_file(p), p);
  EXPECT_EQ(j.find("volume")->as_string(), "data/ct.nrrd");  // stored relative to the session
  Settings b = load_session(p);
  EXPECT_EQ(fs::path(b.volume).lexically_normal(), fs::path(s.volume).lexically_normal());
  EXPECT_EQ(b.raw.dims, s.raw.dims);
  EXPECT_EQ(b.raw.type, s.raw.type);
  EXPECT_TRUE(b.raw.big_endian);
  EXPECT_EQ(b.raw.spacing->z, 2);
  EXPECT_EQ(*b.tf, *s.tf);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR((*b.camera.orientation)[size_t(k)], (*s.camera.orientation)[size_t(k)], 1e-15);
  EXPECT_EQ(b.camera.orbit.zoom, 2);
  EXPECT_EQ(b.scene.method, Method::preint_exact);
  EXPECT_EQ(b.scene.step, 0.25);
  EXPECT_EQ(*b.scene.threshold, 12.5);
  EXPECT_FLOAT_EQ(b.engine.ert, 0.01f);
  EXPECT_FALSE(b.engine.ess);
  EXPECT_EQ(b.scene.window->lo, -200);
  EXPECT_EQ(b.scene.table_size, 4096);
  // Outside the session's folder the path stays absolute; built-ins stay as they are.
  s.volume = "builtin:ramp";
  save_session(s, p);
  EXPECT_EQ(load_session(p).volume, "builtin:ramp");
}

TEST(SessionFile, DefaultsAndTfByPath) {
  TempDir d;
  d.file("tf.json", R"({"opacity": [[0, 0], [1, 0.5]], "color": [[0, 1, 1, 1]]})");
  std::string p = d.file("s.json", R"({"volume": "v.raw", "tf": "tf.json"})");
  Settings s = load_session(p);
  EXPECT_EQ(fs::path(s.volume), (d.path / "v.raw").lexically_normal());
  // A TF named by path is read with the volume (settings.h), resolved against the session.
  ASSERT_TRUE(s.tf_path.has_value());
  EXPECT_FALSE(s.tf.has_value());
  EXPECT_EQ(fs::path(*s.tf_path), (d.path / "tf.json").lexically_normal());
  EXPECT_EQ(load_any_tf(*s.tf_path).opacity.size(), 2u);
  EXPECT_EQ(s.scene.method, Method::preint);
  EXPECT_EQ(s.scene.table_size, 256);
  EXPECT_FALSE(s.scene.window.has_value());
}

TEST(SessionFile, MalformedAndOutOfRangeValuesNameTheKey) {
  auto m = [](const std::string& body) {
    return message([&] { settings_from_json(Json::parse(body, "s.json"), "s.json", "/tmp"); });
  };
  const std::string v = R"("volume": "builtin:ramp")";
  EXPECT_EQ(m("[]"), "s.json: a session must be a JSON object");
  EXPECT_EQ(m("{}"), "s.json: missing \"volume\"");
  EXPECT_TRUE(contains(m(R"({"volume": ""})"), "\"volume\" is empty"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "step": -1})"), "\"step\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "ert": 1})"), "\"ert\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "table_size": 300})"), "\"table_size\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "window": [5, 1]})"), "\"window\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "window": [1]})"), "\"window\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "method": "best"})"), "unknown method"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "ess": 1})"), "\"ess\" must be true or false"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "camera": {"orientation": [0, 0, 0, 0]}})"), "non-zero quaternion"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "camera": {"fov": 180}})"), "\"camera.fov\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "camera": {"zoom": 0}})"), "\"camera.zoom\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "raw": {"dims": [1, 2]}})"), "\"raw.dims\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "raw": {"dims": [0, 2, 2]}})"), "\"raw.dims\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "raw": {"spacing": [1, 0, 1]}})"), "\"raw.spacing\" must be positive"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "raw": {"type": "uint7"}})"), "unknown sample type"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "raw": {"endian": "middle"}})"), "\"raw.endian\""));
  EXPECT_TRUE(contains(m("{" + v + R"(, "tf": {"opacity": [[0, 1]], "color": [[0, 1, 1, 1]]}})"), "opacity point 0"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "tf": {"opacity": [], "color": [[0, 1, 1, 1]]}})"), "no points"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "tf": {"opacity": [[1, 0.1], [0, 0.1]], "color": [[0, 1, 1, 1]]}})"),
                       "strictly increasing"));
  EXPECT_TRUE(contains(m("{" + v + R"(, "tf": "missing.json"})"), "cannot open"));
  EXPECT_TRUE(contains(message([] { load_session("/nonexistent/s.json"); }), "cannot open"));
  for (const std::string& e : {m("{" + v + R"(, "step": -1})"), m("{}")}) EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(SessionFile, DevicesFoldersAndHugeFilesAreRefusedBeforeReading) {
  // Reading /dev/zero would never end: every JSON reader refuses what is not a regular file.
  EXPECT_EQ(message([] { load_session("/dev/zero"); }), "/dev/zero: cannot open (not a regular file)");
  EXPECT_EQ(message([] { load_tf("/dev/zero"); }), "/dev/zero: cannot open (not a regular file)");
  TempDir d;
  EXPECT_TRUE(contains(message([&] { load_session(d.path.string()); }), "not a regular file"));
  // A sparse file of 64 MiB + 1 byte: refused by its size, without reading it.
  const std::string big = d.name("big.json");
  {
    std::ofstream f(big, std::ios::binary);
    f.seekp(std::streamoff(kMaxTextFileBytes));
    f.put('}');
  }
  EXPECT_EQ(message([&] { load_session(big); }), big + ": 67108865 bytes is too large for a JSON or text file");
}

}  // namespace
}  // namespace tauview
