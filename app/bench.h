// `tauview bench`: the paper's Table 1 (and a large scene) measured on this machine, with image
// quality against the ground-truth `reference` renderer. run_bench() does the work and returns
// plain numbers; the command (cmd_bench.cpp) prints them as text or JSON, and report/ draws the
// figures. Tests drive run_bench() directly at tiny sizes.
#pragma once

#include <array>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "camera.h"
#include "io/image_io.h"
#include "io/volume_io.h"
#include "json.h"
#include "render.h"
#include "settings.h"
#include "tables.h"

namespace tauview::bench {

// The bench's defaults as a settings preset (settings.h): the one settings model with an orbit
// at elevation 20 and threshold 32 (the Table 1 scene's), ERT 0.004, 256-entry tables, every
// core, the best ISA, and no layout (both layouts are timed). The volume is empty: the table1
// scene's own (neghip, else builtin:marschner-lobb), as is the TF (tf_path and tf unset).
// The method, d and orientation do not apply: the bench renders every method and d over an orbit.
Settings bench_settings();
// The layouts the bench times: the settings' one, else both.
std::vector<Layout> bench_layouts(const Settings& s);

struct BenchConfig {
  // What the rows render, from the one settings model (bench_settings() by default): volume,
  // raw options, TF, orbit (azimuth = the first view), threshold, table size, ERT, threads, ISA,
  // layout and lighting (shading.on: every row and the reference lit).
  Settings settings = bench_settings();
  // What only the bench has: which scenes, the orbit's views and reps, the rows and the sweep.
  std::string scenes = "table1";          // table1 | large | all
  std::vector<int> table_sizes{256, 1024, 4096};  // the table-size section (standard, preint at the larger d)
  std::optional<std::array<int, 2>> size; // replaces the scene's image size
  double orbit_deg = 360;
  int views = 16;
  int reps = 5;
  std::vector<Method> methods{Method::standard, Method::preint, Method::preint_simple, Method::preint_exact,
                              Method::preint_full};
  std::vector<double> steps{0.45, 0.9};
  std::vector<double> sweep_steps{0.25, 0.35, 0.45, 0.6, 0.75, 0.9, 1.2, 1.5, 2.0};
  bool sweep = true;        // the d sweep (trade-off curve, fastest-at-equal-quality)
  bool extras = true;       // one-thread speed ratios and TF-change costs
  double reference_step = 1.0 / 16;        // grid units, table1 scene
  double large_reference_step = 1.0 / 8;   // large scene (its ground truth costs seconds per view)
  std::optional<std::string> shared_dir;  // tried before ../shared and the source tree's
  std::FILE* log = stderr;  // progress lines; nullptr = silent
};

struct Row {
  std::string scene;
  Method method = Method::preint;
  double step = 0;
  bool ess = true;
  Layout layout = Layout::plain;
  Isa isa = Isa::scalar;
  int threads = 0;
  char letter = 0;          // Table 1 row a-f, 0 when the paper has none
  double paper_fps = 0;     // 0 when the paper has no figure
  double median_ms = 0, min_ms = 0, max_ms = 0;
  double samples = 0;       // mean RenderStats::samples per frame over the views
  double nominal = 0;       // mean RenderStats::nominal_samples per frame
  std::optional<double> rmse;  // against reference, RGB over black in [0, 1]
  // Shaded runs, for standard, preint and preint-full with ESS: the same variant rendered unlit,
  // timed in the same interleaved passes (the cost of lighting is median_ms / unshaded_ms).
  std::optional<double> unshaded_ms;
  double fps() const { return median_ms > 0 ? 1000.0 / median_ms : 0; }
  double msamples_per_s() const { return median_ms > 0 ? samples / (median_ms * 1e3) : 0; }
  double ns_per_nominal() const { return nominal > 0 ? median_ms * 1e6 / nominal : 0; }
};

struct SweepPoint {
  Method method;
  double step;
  double median_ms;
  double rmse;
};

// standard (point table) and preint (summed table) at the table's larger d (ESS on, the faster
// layout) with another table size.
struct TableSizePoint {
  Method method = Method::preint;
  int size = 256;
  size_t bytes = 0;  // the method's table: size x 4 floats
  double median_ms = 0;
  double rmse = 0;
};

struct TfChangeCost {
  double bake_us = 0;      // bake() of the summed, point and colour tables (no 2D table)
  double classify_us = 0;  // classify_macrocells()
  double full_ms = 0;      // preint-full's 2D table alone (full_table(), 256 entries, one core)
  double full_1024_ms = 0, full_4096_ms = 0;  // the same with 1024 and 4096 entries
  double lit_full_bake_ms = 0;  // bake_for() of shaded preint-full (256 entries), as a lit TF edit
};

// One-thread speed ratios, preint at the table's larger d.
struct SpeedRatios {
  Method method = Method::preint;
  double step = 0;
  double scalar_noess_ms = 0, scalar_ess_ms = 0;
  double best_ms = 0;      // best ISA, ESS on, faster layout, one thread
  Isa best_isa = Isa::scalar;
  Layout best_layout = Layout::plain;
  double best_threads_ms = 0;  // same on all threads (from the table)
  // Every ISA this build and CPU have, ESS on, plain layout, all threads.
  std::vector<std::pair<Isa, double>> per_isa_ms;
};

// The paper's claim: preint at d = 0.9 looks as good as standard at d = 0.45 and is >= 2x faster.
struct Claim {
  bool measured = false;
  double standard_step = 0.45, preint_step = 0.9;
  double standard_rmse = 0, preint_rmse = 0;
  double standard_ms = 0, preint_ms = 0;
  bool quality_holds = false, speed_holds = false;
  // Fastest sweep point with RMSE <= standard's at 0.45.
  bool fastest_found = false;
  SweepPoint fastest{Method::standard, 0, 0, 0};
};

struct SceneResult {
  std::string name;
  std::string volume_desc, tf_desc, camera_desc;
  std::vector<std::string> notes;
  int width = 0, height = 0, views = 0, reference_views = 0;
  double reference_step = 0;
  std::optional<double> threshold;  // data value; none = off
  float ert = 0;
  int table_size = 256;
  size_t plain_bytes = 0, redundant_bytes = 0;
  // Shaded runs: the shading layout's size and how long its precomputation took.
  size_t gradient_bytes = 0;
  double gradient_ms = 0;
  std::vector<Row> rows;
  std::vector<SweepPoint> sweep;
  std::vector<TableSizePoint> table_sizes;
  std::optional<TfChangeCost> tf_cost;
  std::optional<SpeedRatios> ratios;
  Claim claim;
  // View 0 images for the report: reference, and each (method, d) of the table and sweep.
  ImageF reference_image;
  std::map<std::pair<Method, double>, ImageF> images;
};

struct BenchResult {
  std::string cpu;
  int threads = 0;
  Isa isa = Isa::scalar;  // what `--isa` resolved to
  std::string load_before, load_after;  // /proc/loadavg: the machine's other load during the run
  Shading shading;  // what every row used (shading.on: lit)
  std::vector<SceneResult> scenes;
};

// The large scene's table rows: standard and preint at d = 0.5 unlit; shaded, standard, preint
// and preint-full at d = 0.45, 0.5 and 0.9.
struct LargeRows {
  std::vector<Method> methods;
  std::vector<double> steps;
};
LargeRows large_scene_rows(bool shaded);

// Throws Error for unusable input (missing files, an ISA this CPU or build lacks).
BenchResult run_bench(const BenchConfig& config);

// RMSE over all RGB channels of two equally sized images; PSNR = 20 log10(1 / RMSE), +inf for
// RMSE 0 (printed "inf", JSON null).
double rmse(const ImageF& a, const ImageF& b);
double psnr(double rmse);
std::string format_psnr(double psnr);

// The paper's Table 1 frame rate for a method and d, 0 when it has none; letter a-f or 0.
double paper_fps(Method m, double step, char* letter = nullptr);
// "model name" from /proc/cpuinfo, "unknown" when absent.
std::string cpu_model();

Json to_json(const BenchResult& r);
std::string format_text(const BenchResult& r);
// The table1.md report (Markdown).
std::string format_markdown(const BenchResult& r);

// Shared by bench.cpp and bench_output.cpp: printf-style formatting of one number; whether two
// step sizes are the same d.
std::string fmt(const char* f, double v);
bool same_step(double a, double b);

// The first existing "<dir>/<rel>" over shared_dir, ../shared (from the working directory) and
// the source tree's ../shared, or "" (the bench scenes' volumes and TFs).
std::string find_shared_file(const std::optional<std::string>& shared_dir, const std::string& rel);

}  // namespace tauview::bench
