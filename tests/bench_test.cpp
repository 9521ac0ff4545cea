// `tauview bench` at tiny sizes: its JSON, metrics, nominal-sample accounting, report files and
// option errors. Timings are never asserted (speed is what the bench itself reports).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench.h"
#include "error.h"
#include "image_read.h"
#include "io/image_io.h"
#include "json.h"
#include "report/bench_report.h"
#include "report/canvas.h"
#include "test_util.h"
#include "volume.h"

namespace tauview {
namespace {

using test::RunResult;
using test::run_tauview;

std::string out_dir(const std::string& name) {
  std::string d = std::string(TAUVIEW_TEST_OUTPUT_DIR) + "/bench/" + name;
  std::filesystem::create_directories(d);
  return d;
}

bench::BenchConfig tiny_config() {
  bench::BenchConfig c;
  c.settings.volume = "builtin:marschner-lobb";
  c.size = std::array<int, 2>{32, 32};
  c.views = 2;
  c.reps = 1;
  c.log = nullptr;
  c.extras = false;
  c.sweep = false;
  c.reference_step = 0.25;
  return c;
}

TEST(BenchJson, PrintsOneObjectWithEveryKey) {
  RunResult r = run_tauview(
      "bench --json --quiet --volume builtin:marschner-lobb --size 32 --views 2 --reps 1 --no-sweep", false);
  ASSERT_EQ(r.status, 0) << r.out;
  Json j = Json::parse(r.out, "bench stdout");  // throws if anything but one JSON value is printed
  ASSERT_TRUE(j.is_object());
  for (const char* k : {"cpu", "threads", "isa", "rows"}) EXPECT_NE(j.find(k), nullptr) << k;
  EXPECT_TRUE(j.find("cpu")->is_string());
  // --threads not given: every hardware thread.
  EXPECT_EQ(j.find("threads")->as_number(), double(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_EQ(j.find("isa")->as_string(), isa_name(best_isa()));
  const Json& rows = *j.find("rows");
  ASSERT_TRUE(rows.is_array());
  // 5 methods x 2 d x ESS on/off x 2 layouts: each combination exactly once.
  EXPECT_EQ(rows.items().size(), 40u);
  std::set<std::string> combos;
  std::map<double, double> nominal_by_step;
  for (const Json& row : rows.items()) {
    for (const char* k : {"scene", "method", "step", "ess", "layout", "isa", "median_ms", "fps", "samples",
                          "nominal_samples", "ns_per_nominal_sample", "rmse", "psnr"})
      ASSERT_NE(row.find(k), nullptr) << k;
    const std::string method = row.find("method")->as_string();
    const double step = row.find("step")->as_number();
    EXPECT_EQ(row.find("scene")->as_string(), "table1");
    EXPECT_TRUE(step == 0.45 || step == 0.9) << step;
    EXPECT_TRUE(row.find("layout")->as_string() == "plain" || row.find("layout")->as_string() == "redundant");
    EXPECT_EQ(row.find("isa")->as_string(), isa_name(best_isa()));
    combos.insert(method + row.find("step")->dump() + row.find("ess")->dump() + row.find("layout")->as_string());
    // The derived columns follow from the measured ones.
    const double ms = row.find("median_ms")->as_number(), nominal = row.find("nominal_samples")->as_number();
    EXPECT_GT(ms, 0);
    EXPECT_DOUBLE_EQ(row.find("fps")->as_number(), 1000.0 / ms);
    EXPECT_DOUBLE_EQ(row.find("ns_per_nominal_sample")->as_number(), ms * 1e6 / nominal);
    EXPECT_LE(row.find("min_ms")->as_number(), ms);
    EXPECT_GE(row.find("max_ms")->as_number(), ms);
    // Samples taken never exceed the nominal count by more than the partial segments (one per ray).
    EXPECT_GT(row.find("samples")->as_number(), 0);
    EXPECT_LE(row.find("samples")->as_number(), nominal + 32 * 32 + 1);
    // Nominal samples depend on the geometry and d only (the same for every method, ESS, layout).
    auto [it, fresh] = nominal_by_step.emplace(step, nominal);
    if (!fresh) {
      EXPECT_EQ(nominal, it->second) << method;
    }
    const double rmse = row.find("rmse")->as_number();
    EXPECT_GE(rmse, 0);
    EXPECT_LT(rmse, 0.2) << method << " d=" << step;
    if (rmse > 0) {
      EXPECT_NEAR(row.find("psnr")->as_number(), -20 * std::log10(rmse), 1e-9);
    } else {
      EXPECT_TRUE(row.find("psnr")->is_null());
    }
  }
  EXPECT_EQ(combos.size(), 40u);
  // Half the step, twice the nominal samples.
  ASSERT_EQ(nominal_by_step.size(), 2u);
  EXPECT_NEAR(nominal_by_step[0.45] / nominal_by_step[0.9], 2.0, 0.01);
}

// The JSON's numbers are the measurements of the scene it names, not merely numbers: every row's
// samples, nominal samples and RMSE are recomputed here from the bench's documented set-up
// (docs/bench.md: the volume's default TF for a --volume, threshold 32, ERT 0.004, 256-entry
// tables, views at azimuth 360 k / views and elevation 20, fov 30; ground truth `reference` at
// sub-step 1/16; RMSE over the RGB of all views over black) with the library's renderer. Exact
// for the counts; the RMSE to 1e-9 (the same kernels on the same ISA give the same pixels; the
// JSON prints 17 digits).
TEST(BenchJson, RowsAreTheMeasuresOfTheirScene) {
  RunResult r = run_tauview(
      "bench --json --quiet --volume builtin:marschner-lobb --size 24x20 --views 2 --reps 1 --no-sweep --threads 1",
      false);
  ASSERT_EQ(r.status, 0) << r.out;
  const Json j = Json::parse(r.out, "bench stdout");
  const Json& rows = *j.find("rows");
  ASSERT_EQ(rows.items().size(), 40u);  // 5 methods x 2 d x ESS on/off x 2 layouts

  const auto pv = test::prepare(make_builtin("marschner-lobb"));
  const TransferFunction tf = default_tf(pv->volume());
  const int w = 24, h = 20;
  std::vector<Camera> cams;
  for (int k = 0; k < 2; ++k) {
    OrbitParams p;
    p.azimuth_deg = 360.0 * k / 2, p.elevation_deg = 20;
    cams.push_back(orbit_camera(p, pv->volume().bounding_radius()));
  }
  Renderer renderer(1);
  std::vector<ImageF> refs;
  {
    Scene s = make_scene(pv, tf, Method::preint, 0.45, 32.0);
    RenderOptions o;
    o.method = Method::reference;
    o.width = w, o.height = h;
    o.reference_step = 1.0 / 16;
    o.threads = 1;
    for (const Camera& cam : cams) {
      Frame f;
      renderer.render(s, cam, o, f);
      refs.push_back(composite(f, {0, 0, 0}));
    }
  }
  for (const Json& row : rows.items()) {
    const Method m = parse_method(row.find("method")->as_string());
    const double d = row.find("step")->as_number();
    SCOPED_TRACE(row.dump());
    Scene s = make_scene(pv, tf, m, d, 32.0);
    RenderOptions o;
    o.method = m;
    o.width = w, o.height = h;
    o.ert = 0.004f;
    o.ess = row.find("ess")->as_bool();
    o.layout = row.find("layout")->as_string() == "plain" ? Layout::plain : Layout::redundant;
    o.isa = parse_isa(row.find("isa")->as_string());
    o.threads = 1;
    double samples = 0, nominal = 0, sq = 0;
    size_t count = 0;
    for (size_t k = 0; k < cams.size(); ++k) {
      Frame f;
      RenderStats st = renderer.render(s, cams[k], o, f);
      samples += double(st.samples) / 2, nominal += st.nominal_samples / 2;
      ImageF img = composite(f, {0, 0, 0});
      for (size_t i = 0; i < img.rgb.size(); ++i) {
        const double e = double(img.rgb[i]) - double(refs[k].rgb[i]);
        sq += e * e;
      }
      count += img.rgb.size();
    }
    const double rmse = std::sqrt(sq / double(count));
    EXPECT_EQ(row.find("samples")->as_number(), samples);
    EXPECT_EQ(row.find("nominal_samples")->as_number(), nominal);
    EXPECT_NEAR(row.find("rmse")->as_number(), rmse, 1e-9);
    EXPECT_GT(rmse, 1e-4);  // not vacuous: the methods differ from the ground truth
  }
}

TEST(BenchMetrics, RmseAndPsnrKnownValues) {
  ImageF a, b;
  a.width = b.width = 4, a.height = b.height = 3;
  a.rgb.assign(36, 0.25f);
  b.rgb.assign(36, 0.35f);
  EXPECT_EQ(bench::rmse(a, a), 0.0);
  EXPECT_NEAR(bench::rmse(a, b), 0.1, 1e-6);
  EXPECT_NEAR(bench::psnr(0.1), 20.0, 1e-9);
  EXPECT_NEAR(bench::psnr(0.01), 40.0, 1e-9);
  // Identical images: PSNR is +inf, printed "inf" and written to JSON as null.
  EXPECT_TRUE(std::isinf(bench::psnr(0.0)) && bench::psnr(0.0) > 0);
  EXPECT_EQ(bench::format_psnr(bench::psnr(0.0)), "inf");
  bench::BenchResult r;
  r.cpu = "test";
  bench::SceneResult s;
  bench::Row row;
  row.scene = "table1", row.median_ms = 1, row.rmse = 0.0;
  s.rows.push_back(row);
  r.scenes.push_back(s);
  Json j = Json::parse(bench::to_json(r).dump(), "to_json");
  const Json& jr = j.find("rows")->items().at(0);
  EXPECT_TRUE(jr.find("psnr")->is_null());
  EXPECT_EQ(jr.find("rmse")->as_number(), 0.0);
  EXPECT_NE(bench::format_text(r).find("inf"), std::string::npos);
}

// A `reference` row is rendered exactly like the cached ground truth: RMSE 0, PSNR inf / null.
// Every row carries the lighting it was rendered with, in the session's JSON form of the
// shading (one form; "on" and "segments" named "shade" and "segment_lighting").
TEST(BenchJson, RowsCarryTheLightingTheyUsed) {
  bench::BenchResult r;
  r.cpu = "test";
  Shading& l = r.shading;
  l.on = true, l.ambient = 0.15, l.diffuse = 0.65, l.specular = 0.35, l.specular_power = 23.5;
  l.headlight = false, l.light_azimuth = 30, l.light_elevation = -12.5;
  l.segments = SegmentLighting::constant;
  l.gradient_opacity = true, l.gradient_lo = 0.1, l.gradient_hi = 7.75;
  bench::SceneResult s;
  bench::Row row;
  row.scene = "table1", row.median_ms = 1;
  s.rows.push_back(row);
  r.scenes.push_back(s);
  const Json j = Json::parse(bench::to_json(r).dump(), "to_json");
  const Json& jr = j.find("rows")->items().at(0);
  EXPECT_TRUE(jr.find("shade")->as_bool());
  EXPECT_EQ(jr.find("ambient")->as_number(), 0.15);
  EXPECT_EQ(jr.find("diffuse")->as_number(), 0.65);
  EXPECT_EQ(jr.find("specular")->as_number(), 0.35);
  EXPECT_EQ(jr.find("specular_power")->as_number(), 23.5);
  EXPECT_EQ(jr.find("light")->as_string(), "fixed:30,-12.5");
  EXPECT_EQ(jr.find("segment_lighting")->as_string(), "constant");
  EXPECT_EQ(jr.find("gradient_opacity")->as_string(), "0.1,7.75");
  EXPECT_EQ(jr.find("on"), nullptr);
  EXPECT_EQ(jr.find("segments"), nullptr);
  r.shading = Shading{};
  const Json u = Json::parse(bench::to_json(r).dump(), "to_json");
  const Json& ur = u.find("rows")->items().at(0);
  EXPECT_FALSE(ur.find("shade")->as_bool());
  EXPECT_EQ(ur.find("light")->as_string(), "head");
  EXPECT_EQ(ur.find("segment_lighting")->as_string(), "interpolated");
  EXPECT_EQ(ur.find("gradient_opacity")->as_string(), "off");
}

TEST(BenchMetrics, ReferenceAgainstItselfIsExact) {
  bench::BenchConfig c = tiny_config();
  c.methods = {Method::reference};
  c.steps = {0.5};
  c.settings.engine.layout = Layout::plain;
  bench::BenchResult r = bench::run_bench(c);
  const auto& rows = r.scenes.at(0).rows;
  ASSERT_EQ(rows.size(), 2u);
  for (auto& row : rows) {
    ASSERT_TRUE(row.rmse.has_value());
    EXPECT_EQ(*row.rmse, 0.0);
    EXPECT_TRUE(std::isinf(bench::psnr(*row.rmse)));
  }
  Json j = Json::parse(bench::to_json(r).dump(), "to_json");
  for (const Json& row : j.find("rows")->items()) {
    EXPECT_EQ(row.find("rmse")->as_number(), 0.0);
    EXPECT_TRUE(row.find("psnr")->is_null());
  }
}

TEST(BenchMetrics, PaperTable1Rows) {
  char l = 0;
  EXPECT_EQ(bench::paper_fps(Method::standard, 0.45, &l), 5.5);
  EXPECT_EQ(l, 'a');
  EXPECT_EQ(bench::paper_fps(Method::preint_simple, 0.9, &l), 7.6);
  EXPECT_EQ(l, 'f');
  EXPECT_EQ(bench::paper_fps(Method::preint_full, 0.9, &l), 0.0);
  EXPECT_EQ(l, 0);
}

// An orthographic camera on +z looking at a 17x9x5 box (extent 16x8x4): with the zoom chosen so
// that a pixel is 0.5 world units, exactly 32 x 16 pixel centres fall inside the box and each
// ray crosses its full depth 4, so nominal samples = 32 * 16 * 4 / d.
TEST(BenchNominal, OrthoBoxMatchesAnalyticPathLength) {
  const std::string dir = out_dir("nominal");
  const std::string raw = dir + "/box_17x9x5.raw";
  {
    std::ofstream f(raw, std::ios::binary);
    std::string data(17 * 9 * 5, char(100));
    f.write(data.data(), std::streamsize(data.size()));
  }
  bench::BenchConfig c = tiny_config();
  c.settings.volume = raw;
  c.settings.raw.dims = std::array<int64_t, 3>{17, 9, 5};
  c.size = std::array<int, 2>{64, 64};
  c.views = 1;
  OrbitParams& orbit = c.settings.camera.orbit;
  orbit.elevation_deg = 0, orbit.azimuth_deg = 0, orbit.ortho = true;
  const double radius = 0.5 * std::sqrt(16.0 * 16 + 8 * 8 + 4 * 4);
  orbit.zoom = 2 * radius / (0.5 * 64);  // view height 32 world units over 64 pixels
  c.methods = {Method::preint};
  c.steps = {0.5, 0.3};
  c.settings.engine.layout = Layout::plain;
  bench::BenchResult r = bench::run_bench(c);
  ASSERT_EQ(r.scenes.size(), 1u);
  ASSERT_EQ(r.scenes[0].rows.size(), 4u);  // 2 d x ESS on/off
  for (auto& row : r.scenes[0].rows) {
    double expected = 32.0 * 16.0 * 4.0 / row.step;
    EXPECT_NEAR(row.nominal, expected, expected * 1e-5) << "d=" << row.step << " ess=" << row.ess;
    EXPECT_NEAR(row.ns_per_nominal(), row.median_ms * 1e6 / expected, 1e-6 * row.ns_per_nominal());
  }
}

TEST(BenchRows, EssAndLayoutDoNotChangeTheImage) {
  bench::BenchConfig c = tiny_config();
  c.methods = {Method::standard, Method::preint};
  bench::BenchResult r = bench::run_bench(c);
  const auto& rows = r.scenes.at(0).rows;
  ASSERT_EQ(rows.size(), 16u);
  for (auto& a : rows)
    for (auto& b : rows)
      if (a.method == b.method && a.step == b.step) {
        ASSERT_TRUE(a.rmse && b.rmse);
        // ESS and the layout change what is read, not what is computed: the images are the same
        // bit for bit, so their error against the reference is exactly equal.
        EXPECT_EQ(*a.rmse, *b.rmse) << method_name(a.method) << " d=" << a.step;
        EXPECT_GE(a.samples, 1);
      }
  // Skipping can only remove samples.
  for (auto& a : rows)
    for (auto& b : rows)
      if (a.method == b.method && a.step == b.step && a.layout == b.layout && a.ess && !b.ess) {
        EXPECT_LE(a.samples, b.samples);
      }
}

// A shaded run: the lit rows of standard, preint and preint-full with ESS carry their unlit
// twin's time, others do not; the text gains the shaded table (one line per method and d, its
// ratio the two medians' quotient), the gradients' cost and the shading targets; the JSON rows
// gain the twin's time and ratio. An unlit run prints none of it.
TEST(BenchText, ShadedRowsGetTheirOwnTable) {
  bench::BenchConfig c = tiny_config();
  c.methods = {Method::standard, Method::preint, Method::preint_exact, Method::preint_full};
  c.settings.engine.layout = Layout::plain;
  c.settings.shading.on = true;
  bench::BenchResult r = bench::run_bench(c);
  const auto& rows = r.scenes.at(0).rows;
  ASSERT_EQ(rows.size(), 16u);  // 4 methods x 2 d x ESS on/off
  for (auto& row : rows) {
    const bool twin = row.ess && row.method != Method::preint_exact;
    EXPECT_EQ(row.unshaded_ms.has_value(), twin) << method_name(row.method) << " d=" << row.step << " ess=" << row.ess;
    if (row.unshaded_ms) {
      EXPECT_GT(*row.unshaded_ms, 0);
    }
  }
  EXPECT_GT(r.scenes[0].gradient_bytes, 0u);
  const std::string text = bench::format_text(r);
  EXPECT_NE(text.find("shaded: ambient 0.1, diffuse 0.7, specular 0.2, power 10, light head"), std::string::npos) << text;
  EXPECT_NE(text.find("gradients: "), std::string::npos);
  EXPECT_NE(text.find("target: shaded preint-full d=0.9 >= 600 fps; measured"), std::string::npos);
  EXPECT_NE(text.find("target: shaded/unshaded <= 1.6x (preint-full d=0.9); measured"), std::string::npos);
  // The shaded table: its header, then one line per (method, d) with a twin.
  const size_t h = text.find("shaded ms");
  ASSERT_NE(h, std::string::npos);
  std::istringstream lines(text.substr(text.rfind('\n', h) + 1));
  std::string line;
  std::getline(lines, line);
  for (const char* col : {"method", "d", "layout", "fps", "unshaded ms", "unshaded fps", "shaded/unshaded", "RMSE (shaded ref)"})
    EXPECT_NE(line.find(col), std::string::npos) << col;
  int n = 0;
  while (std::getline(lines, line) && !line.empty()) {
    std::istringstream f(line);
    std::string method, d, layout, ms, fps, ums, ufps, ratio, err;
    ASSERT_TRUE(f >> method >> d >> layout >> ms >> fps >> ums >> ufps >> ratio >> err) << line;
    EXPECT_TRUE(method == "standard" || method == "preint" || method == "preint-full") << line;
    EXPECT_EQ(layout, "plain");
    EXPECT_EQ(ratio.back(), 'x');
    // The ratio is the two medians' quotient (printed to 2 decimals).
    const bench::Row* row = nullptr;
    for (auto& q : rows)
      if (method_name(q.method) == method && q.ess && std::abs(q.step - std::stod(d)) < 1e-9) row = &q;
    ASSERT_TRUE(row && row->unshaded_ms) << line;
    EXPECT_NEAR(std::stod(ratio), row->median_ms / *row->unshaded_ms, 0.0051) << line;
    EXPECT_NEAR(std::stod(ms), row->median_ms, 0.00051) << line;
    EXPECT_GT(std::stod(err), 0) << line;
    ++n;
  }
  EXPECT_EQ(n, 6);
  const Json j = bench::to_json(r);
  for (const Json& row : j.find("rows")->items()) {
    ASSERT_NE(row.find("unshaded_median_ms"), nullptr);
    ASSERT_NE(row.find("shaded_over_unshaded"), nullptr);
    if (!row.find("unshaded_median_ms")->is_null()) {
      EXPECT_DOUBLE_EQ(row.find("shaded_over_unshaded")->as_number(),
                       row.find("median_ms")->as_number() / row.find("unshaded_median_ms")->as_number());
    }
  }
  // Unlit: no twin, no shaded section.
  c.settings.shading.on = false;
  c.methods = {Method::preint_full};
  bench::BenchResult u = bench::run_bench(c);
  for (auto& row : u.scenes.at(0).rows) EXPECT_FALSE(row.unshaded_ms);
  EXPECT_EQ(bench::format_text(u).find("shaded"), std::string::npos);
}

// Issue 11's shaded rows on the large scene: standard, preint and preint-full at the Table 1
// distances 0.45 and 0.9 (and 0.5, the unlit target's d); unlit, standard and preint at 0.5.
TEST(BenchRows, LargeSceneShadedRowsCoverTheTable1Distances) {
  const bench::LargeRows unlit = bench::large_scene_rows(false);
  EXPECT_EQ(unlit.methods, (std::vector<Method>{Method::standard, Method::preint}));
  EXPECT_EQ(unlit.steps, (std::vector<double>{0.5}));
  const bench::LargeRows lit = bench::large_scene_rows(true);
  EXPECT_EQ(lit.methods, (std::vector<Method>{Method::standard, Method::preint, Method::preint_full}));
  EXPECT_EQ(lit.steps, (std::vector<double>{0.45, 0.5, 0.9}));
}

TEST(BenchReport, WritesEveryFileAtTheDocumentedSize) {
  bench::BenchConfig c = tiny_config();
  c.methods = {Method::standard, Method::preint};
  c.sweep = true;
  c.sweep_steps = {0.45, 0.9};
  const std::string dir = out_dir("report");
  bench::BenchResult r = bench::run_bench(c);
  report::write_bench_report(dir, r);
  for (const char* f : {"table1.md", "figure4.png", "tradeoff.png", "tradeoff.csv", "error_standard_0.45.png",
                        "error_standard_0.9.png", "error_preint_0.45.png", "error_preint_0.9.png"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + f)) << f;
  Image8 fig = read_png(dir + "/figure4.png");
  // Label column 120 + (2 d + reference) x (32 + 8); title 24 + 2 methods x (32 + caption 20 + 8).
  EXPECT_EQ(fig.width, 240);
  EXPECT_EQ(fig.height, 144);
  auto s = report::figure4_size(2, 2, 32, 32);
  EXPECT_EQ(fig.width, s[0]);
  EXPECT_EQ(fig.height, s[1]);
  std::ifstream csv(dir + "/tradeoff.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 5 * 2);  // header + 5 methods x 2 d
  std::ifstream md(dir + "/table1.md");
  std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| row | method |"), std::string::npos);
  EXPECT_NE(text.find("CPU: "), std::string::npos);
}

TEST(ReportCanvas, DrawsGlyphsLinesAndImages) {
  report::Canvas c(40, 20, {0, 0, 0});
  const report::Rgb8 w{255, 255, 255};
  // 'L': the left column on all 7 rows, the bottom row across all 5 columns, nothing else.
  c.text(2, 3, "L", w);
  int lit = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) lit += c.get(x, y)[0] == 255;
  EXPECT_EQ(lit, 7 + 4);
  EXPECT_EQ(c.get(2, 3)[0], 255);
  EXPECT_EQ(c.get(6, 9)[0], 255);
  EXPECT_EQ(c.get(6, 8)[0], 0);
  EXPECT_EQ(report::Canvas::text_width("abc"), 17);
  EXPECT_EQ(report::Canvas::text_width("abc", 2), 34);
  // Every printable character the bench writes has a glyph; '~' falls back to the hollow box.
  for (char ch : std::string("0123456789.,-+=:/()[]<>%_*#'?!|^ "))
    EXPECT_NE(&report::glyph(ch), &report::glyph('~')) << ch;
  for (char ch = 'A'; ch <= 'Z'; ++ch) EXPECT_NE(&report::glyph(ch), &report::glyph('~')) << ch;
  for (char ch = 'a'; ch <= 'z'; ++ch) EXPECT_NE(&report::glyph(ch), &report::glyph('~')) << ch;
  EXPECT_EQ(report::glyph('~')[0], 0x1F);
  // A diagonal line lights exactly its end points and one pixel per column between them.
  report::Canvas d(10, 10, {0, 0, 0});
  d.line(1, 1, 8, 8, w);
  int on = 0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) on += d.get(i, j)[0] == 255;
  EXPECT_EQ(on, 8);
  EXPECT_EQ(d.get(1, 1)[0], 255);
  EXPECT_EQ(d.get(8, 8)[0], 255);
  // Images paste at their offset; pixels outside the canvas are dropped.
  Image8 img;
  img.width = 2, img.height = 2, img.channels = 3;
  img.pixels = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
  d.blit(img, 9, 9);
  EXPECT_EQ(d.get(9, 9)[1], 20);
  Image8 out = d.image();
  EXPECT_EQ(out.width, 10);
  EXPECT_EQ(out.pixels.size(), 300u);
}

// The table-size section (issue 4): 16-bit data whose TF has a spike narrower than one cell of
// the 256-entry table (257 raw units). standard point-samples its table, so 256 entries smear
// the spike over two cells and 4096 (16 units each) resolve it: its RMSE must fall by half.
// preint's summed table integrates the continuous TF cell by cell but interpolates linearly
// within a cell, which spreads the spike over the cell: its RMSE falls too.
TEST(BenchTableSizes, FinerTablesResolveANarrowSixteenBitSpike) {
  const std::string dir = out_dir("table_sizes");
  // A gentle ramp along x (29000 to 31000 over 63 voxels, so the spike is a shell about five
  // voxels thick that d = 0.9 samples well) with one 0 and one 65535 voxel, so that the data
  // window, and with it the table, spans the full 16-bit range.
  const int n = 64;
  std::vector<uint16_t> v16(size_t(n) * n * n);
  for (size_t i = 0; i < v16.size(); ++i) v16[i] = uint16_t(29000 + 2000 * int(i % n) / (n - 1));
  v16.front() = 0, v16.back() = 65535;
  const std::string raw = dir + "/ramp16.raw", tf = dir + "/spike.json";
  std::ofstream(raw, std::ios::binary).write(reinterpret_cast<const char*>(v16.data()), std::streamsize(v16.size() * 2));
  std::ofstream(tf) << R"({"unit_distance": 1.0,
    "opacity": [[0, 0.0], [30000, 0.0], [30080, 0.9], [30160, 0.0], [65535, 0.0]],
    "color": [[0, 1.0, 0.8, 0.2], [65535, 0.2, 0.8, 1.0]]})";
  bench::BenchConfig c = tiny_config();
  c.settings.volume = raw;
  c.settings.raw.dims = std::array<int64_t, 3>{n, n, n};
  c.settings.raw.type = SampleType::u16;
  c.settings.tf_path = tf;
  c.settings.scene.threshold = std::nullopt;
  c.methods = {Method::preint};
  c.extras = true;
  c.settings.engine.layout = Layout::plain;
  bench::BenchResult r = bench::run_bench(c);
  ASSERT_EQ(r.scenes.size(), 1u);
  const auto& ts = r.scenes[0].table_sizes;
  ASSERT_EQ(ts.size(), 6u);  // standard, preint x 256, 1024, 4096
  for (int m = 0; m < 2; ++m) {
    EXPECT_EQ(ts[size_t(3 * m)].method, m == 0 ? Method::standard : Method::preint);
    EXPECT_EQ(ts[size_t(3 * m)].size, 256);
    EXPECT_EQ(ts[size_t(3 * m)].bytes, 4096u);
    EXPECT_EQ(ts[size_t(3 * m + 2)].size, 4096);
  }
  for (auto& p : ts) EXPECT_GT(p.median_ms, 0);
  const auto& st = ts;
  EXPECT_GT(st[0].rmse, 0.005) << "the spike must show in standard's 256-entry error";
  EXPECT_LT(st[2].rmse, 0.5 * st[0].rmse) << "standard 256: " << st[0].rmse << ", 4096: " << st[2].rmse;
  // Measured: standard 0.169 / 0.013 / 0.008, preint 0.205 / 0.111 / 0.078 (256 / 1024 / 4096).
  EXPECT_LT(ts[5].rmse, 0.6 * ts[3].rmse) << "preint 256: " << ts[3].rmse << ", 4096: " << ts[5].rmse;
}

// --session gives the table1 scene its volume, TF, threshold, ERT and table size.
TEST(BenchCli, SessionSetsTheScene) {
  const std::string s = out_dir("session") + "/s.json";
  std::ofstream(s) << R"({"volume": "builtin:marschner-lobb", "method": "standard", "step": 0.7,
    "threshold": 40, "ert": 0.01, "table_size": 1024,
    "tf": {"unit_distance": 1.0, "opacity": [[0, 0.0], [90, 0.5], [255, 0.9]], "color": [[0, 1, 0, 0], [255, 0, 0, 1]]}})";
  RunResult r = run_tauview("bench --json --quiet --session " + s + " --size 24 --views 1 --reps 1 --no-sweep", false);
  ASSERT_EQ(r.status, 0) << r.out;
  Json j = Json::parse(r.out, "bench stdout");
  const Json& sc = j.find("scenes")->items().at(0);
  EXPECT_EQ(sc.find("volume")->as_string(), "builtin:marschner-lobb");
  EXPECT_EQ(sc.find("tf")->as_string(), "the session's TF");
  EXPECT_EQ(sc.find("threshold")->as_number(), 40);
  EXPECT_NEAR(sc.find("ert")->as_number(), 0.01, 1e-7);
  EXPECT_EQ(sc.find("table_size")->as_number(), 1024);
  // Explicit options still win, and a stray argument beside a session is still an error.
  r = run_tauview("bench --json --quiet --session " + s + " --tf /nonexistent/tf.json --size 8 --views 1", true);
  EXPECT_EQ(r.status, 1) << r.out;
  r = run_tauview("bench --quiet --session " + s + " stray --size 8 --views 1", true);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("stray"), std::string::npos) << r.out;
}

TEST(BenchCli, BadOptionsGiveOneLineAndFail) {
  for (const char* args : {"bench --views 0", "bench --scene huge", "bench --layout diagonal", "bench --isa mmx",
                           "bench --reps many", "bench --frobnicate", "bench --size 0", "bench stray", "bench --table-size 512",
                           "bench --volume /nonexistent/file.raw --dims 4,4,4", "bench --tf /nonexistent/tf.json"}) {
    RunResult r = run_tauview(std::string(args) + " --quiet", true);
    EXPECT_EQ(r.status, 1) << args << ": " << r.out;
    ASSERT_FALSE(r.out.empty()) << args;
    EXPECT_EQ(r.out.rfind("tauview: ", 0), 0u) << args << ": " << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << args << ": " << r.out;
  }
  for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512}) {
    if (isa_available(isa)) continue;
    RunResult r = run_tauview(std::string("bench --quiet --size 8 --views 1 --isa ") + isa_name(isa), true);
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  }
}

}  // namespace
}  // namespace tauview
