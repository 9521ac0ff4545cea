// The one settings model (app/settings/settings.h): every field has a JSON form and a
// command-line form, and both round trips give the settings back exactly. The field counts
// below make a field added later without its forms fail here: add it to the fixture too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <type_traits>
#include <utility>

#include "bench.h"
#include "cli.h"
#include "json.h"
#include "session.h"
#include "settings.h"

namespace tauview {
namespace {

// [SECTION] Field counts: aggregate initialisation accepts at most as many initialisers as the
// struct has fields.

template <class T>
struct AnyField {
  template <class U, class = std::enable_if_t<!std::is_same_v<std::decay_t<U>, T>>>
  operator U() const;
};
template <class T, class... A>
constexpr auto braces(int) -> decltype(T{std::declval<A>()...}, true) {
  return true;
}
template <class T, class... A>
constexpr bool braces(...) {
  return false;
}
template <class T, class... A>
constexpr int field_count() {
  if constexpr (braces<T, A..., AnyField<T>>(0)) return field_count<T, A..., AnyField<T>>();
  else return int(sizeof...(A));
}

// A failure here means a setting was added or removed: give it its JSON key (session.cpp), its
// option and its settings_to_args() form (app/cli.cpp), a non-default value in full_settings()
// below, then update the count.
static_assert(field_count<Settings>() == 9, "Settings changed: see the comment above");
static_assert(field_count<CameraSettings>() == 2, "CameraSettings changed");
static_assert(field_count<OrbitParams>() == 7, "OrbitParams changed");
static_assert(field_count<SceneSettings>() == 5, "SceneSettings changed");
static_assert(field_count<EngineSettings>() == 5, "EngineSettings changed");
static_assert(field_count<RawOptions>() == 4, "RawOptions changed");
static_assert(field_count<Shading>() == 12, "Shading changed");
static_assert(field_count<DataWindow>() == 2, "DataWindow changed");

// [SECTION] Fixtures: every field away from its default

TransferFunction some_tf() {
  TransferFunction tf;
  tf.opacity = {{-1000, 0}, {37.25, 0.125}, {400, 0.3}};
  tf.color = {{-1000, 0, 0.5, 0}, {400, 1, 0.9, 0.8}};
  return tf;
}

Settings full_settings(const std::string& tf_file) {
  Settings s;
  s.volume = "/data/ct_64x32x16_int16.raw";
  s.raw.dims = std::array<int64_t, 3>{64, 32, 16};
  s.raw.type = SampleType::i16;
  s.raw.big_endian = true;
  s.raw.spacing = Vec3{0.5, 0.1, 2.25};
  s.tf_path = tf_file;
  s.camera.orbit = OrbitParams{12.345678901234567, -33.3, 1.7, 42.5, true, 0.125, -0.3};
  s.camera.orientation = std::array<double, 4>{0.5, 0.5, -0.5, 0.5};
  s.scene.method = Method::preint_exact;
  s.scene.step = 0.3333333333333333;
  s.scene.threshold = 12.7;
  s.scene.window = DataWindow{-200.5, 1200.25};
  s.scene.table_size = 1024;
  s.engine.ert = 0.0123f;
  s.engine.ess = false;
  s.engine.threads = 3;
  s.engine.isa = Isa::sse4;
  s.engine.layout = Layout::redundant;
  Shading& l = s.shading;
  l.on = true;
  l.ambient = 0.15, l.diffuse = 0.65, l.specular = 0.35, l.specular_power = 23.5;
  l.headlight = false, l.light_azimuth = 31.4159, l.light_elevation = -12.5;
  l.segments = SegmentLighting::constant;
  l.gradient_opacity = true, l.gradient_lo = 0.1, l.gradient_hi = 7.75;
  s.target_fps = 60;
  return s;
}

std::string tf_file() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(TAUVIEW_TEST_OUTPUT_DIR) / "settings";
  fs::create_directories(dir);
  const std::string p = (dir / "tf.json").string();
  std::ofstream(p) << tf_to_json(some_tf()).dump() << "\n";
  return p;
}

Settings through_json(const Settings& s) {
  const std::string text = settings_to_json(s).dump();
  return settings_from_json(Json::parse(text, "s.json"), "s.json", "");
}

Settings through_args(const Settings& s) {
  cli::Parser p("tauview test", "[VOLUME] [options]");
  Settings out;
  cli::add_settings_options(p, out);
  EXPECT_TRUE(p.parse(cli::settings_to_args(s)));
  if (!p.positional.empty()) out.volume = p.positional[0];
  return out;
}

// [SECTION] Round trips

TEST(Settings, JsonRoundTripIsTheIdentityForEveryField) {
  const Settings s = full_settings(tf_file());
  EXPECT_TRUE(through_json(s) == s) << settings_to_json(s).dump();
  // The other TF form: the TF itself (as the viewer saves it), not a file.
  Settings inline_tf = s;
  inline_tf.tf_path.reset();
  inline_tf.tf = some_tf();
  EXPECT_TRUE(through_json(inline_tf) == inline_tf);
  // Defaults (and the optionals unset) come back as they are.
  Settings d;
  d.volume = "builtin:ramp";
  EXPECT_TRUE(through_json(d) == d) << settings_to_json(d).dump();
}

TEST(Settings, CommandLineRoundTripIsTheIdentityForEveryField) {
  const Settings s = full_settings(tf_file());
  const std::vector<std::string> args = cli::settings_to_args(s);
  EXPECT_TRUE(through_args(s) == s);
  Settings d;
  d.volume = "builtin:ramp";
  EXPECT_TRUE(through_args(d) == d);
  // The orbit alone (no orientation) comes back as an orbit.
  Settings orbit = s;
  orbit.camera.orientation.reset();
  EXPECT_TRUE(through_args(orbit) == orbit);
}

// Each field on its own: a round trip that lost one field would show which.
TEST(Settings, EachFieldSurvivesBothRoundTripsOnItsOwn) {
  const Settings full = full_settings(tf_file());
  const Settings base = [] {
    Settings b;
    b.volume = "builtin:ramp";
    return b;
  }();
  std::vector<std::pair<const char*, std::function<void(Settings&)>>> fields = {
      {"raw", [&](Settings& s) { s.raw = full.raw; }},
      {"tf_path", [&](Settings& s) { s.tf_path = full.tf_path; }},
      {"camera.orbit", [&](Settings& s) { s.camera.orbit = full.camera.orbit; }},
      {"camera.orientation", [&](Settings& s) { s.camera.orientation = full.camera.orientation; }},
      {"scene", [&](Settings& s) { s.scene = full.scene; }},
      {"engine", [&](Settings& s) { s.engine = full.engine; }},
      {"shading", [&](Settings& s) { s.shading = full.shading; }},
      {"target_fps", [&](Settings& s) { s.target_fps = full.target_fps; }},
  };
  for (auto& [name, set] : fields) {
    Settings s = base;
    set(s);
    ASSERT_FALSE(s == base) << name << " must differ from its default";
    EXPECT_TRUE(through_json(s) == s) << name;
    EXPECT_TRUE(through_args(s) == s) << name;
  }
}

// [SECTION] Precedence and derived inputs

TEST(Settings, ExplicitOptionsWinOverTheSessionAndAnglesDropItsOrientation) {
  const std::string dir = std::string(TAUVIEW_TEST_OUTPUT_DIR) + "/settings";
  std::filesystem::create_directories(dir);
  Settings ses = full_settings(tf_file());
  ses.volume = "builtin:ramp";
  save_session(ses, dir + "/s.json");
  {
    cli::Parser p("tauview test", "[VOLUME] [options]");
    Settings s;
    cli::add_settings_options(p, s);
    ASSERT_TRUE(p.parse({"--session", dir + "/s.json", "--step", "0.75"}));
    Settings want = ses;
    want.scene.step = 0.75;
    EXPECT_TRUE(s == want);
  }
  {
    cli::Parser p("tauview test", "[VOLUME] [options]");
    Settings s;
    cli::add_settings_options(p, s);
    ASSERT_TRUE(p.parse({"--session", dir + "/s.json", "--azimuth", "10", "--tf", "x.json"}));
    EXPECT_FALSE(s.camera.orientation.has_value());
    EXPECT_EQ(s.camera.orbit.azimuth_deg, 10);
    EXPECT_EQ(s.camera.orbit.zoom, ses.camera.orbit.zoom);
    EXPECT_EQ(s.tf_path, std::optional<std::string>("x.json"));
    EXPECT_FALSE(s.tf.has_value());
  }
}

// The bench's defaults are a preset of the one model, not a struct of their own: the defaults
// but for elevation 20 and threshold 32 (docs/bench.md), both layouts when none is set; the
// preset has both forms, like any settings.
TEST(Settings, BenchPresetIsTheDefaultsButElevationAndThreshold) {
  const Settings b = bench::bench_settings();
  Settings expect;
  expect.camera.orbit.elevation_deg = 20;
  expect.scene.threshold = 32.0;
  EXPECT_TRUE(b == expect) << settings_to_json(b).dump();
  EXPECT_TRUE(bench::BenchConfig{}.settings == b);
  Settings named = b;  // a session and the CLI name a volume
  named.volume = "builtin:ramp";
  EXPECT_TRUE(through_json(named) == named) << settings_to_json(named).dump();
  EXPECT_TRUE(through_args(named) == named);
  EXPECT_EQ(bench::bench_layouts(b), (std::vector<Layout>{Layout::plain, Layout::redundant}));
  Settings one = b;
  one.engine.layout = Layout::redundant;
  EXPECT_EQ(bench::bench_layouts(one), std::vector<Layout>{Layout::redundant});
}

TEST(Settings, RenderOptionsAndBakeParamsFollowTheSettings) {
  const Settings s = full_settings("tf.json");
  const RenderOptions o = render_options_for(s);
  EXPECT_EQ(o.method, Method::preint_exact);
  EXPECT_EQ(o.ert, 0.0123f);
  EXPECT_FALSE(o.ess);
  EXPECT_EQ(o.threads, 3);
  EXPECT_EQ(o.isa, Isa::sse4);
  EXPECT_EQ(o.layout, Layout::redundant);
  EXPECT_TRUE(o.shading == s.shading);
  EXPECT_EQ(render_options_for(Settings{}).layout, Layout::plain);
  const Volume v = make_builtin("ramp");
  BakeParams b = bake_params_for(s, v);
  EXPECT_EQ(b.size, 1024);
  EXPECT_EQ(b.step, s.scene.step);
  EXPECT_EQ(b.threshold, s.scene.threshold);
  EXPECT_TRUE(b.window == *s.scene.window);
  EXPECT_FALSE(b.full_table);
  EXPECT_TRUE(b.moments);
  Settings full = s;
  full.scene.method = Method::preint_full;
  full.scene.window.reset();
  b = bake_params_for(full, v);
  EXPECT_TRUE(b.full_table && b.full_back_table);
  EXPECT_TRUE(b.window == default_window(v));
}

}  // namespace
}  // namespace tauview
