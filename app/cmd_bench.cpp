// tauview bench [options]: the paper's Table 1 on this machine (see docs/bench.md).
#include <cstdio>
#include <filesystem>

#include "bench.h"
#include "bench_interactive.h"
#include "render_loop.h"
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "report/bench_report.h"

namespace tauview {

namespace {

// --scene interactive (app/bench_interactive.h) from the parsed options: --volume (with its raw
// options, --tf and an explicit --threshold) replaces the four volumes, --size the view,
// --shade with the lighting options lights it.
int run_interactive(const bench::BenchConfig& b, bool threshold_given, double target_fps, int render_nice, bool json) {
  const Settings& s = b.settings;
  bench::InteractiveConfig c;
  // --shade and the lighting options light every scenario (the options without --shade change
  // nothing, as for render).
  c.shading = s.shading;
  if (!c.shading.on) c.shading = Shading{};
  if (!s.volume.empty()) {
    bench::InteractiveVolume iv;
    iv.name = std::filesystem::path(s.volume).filename().string();
    iv.path = s.volume, iv.raw = s.raw, iv.tf = s.tf_path;
    if (threshold_given) iv.threshold = s.scene.threshold;
    c.volumes.push_back(iv);
  }
  if (b.size) c.size = *b.size;
  c.threads = s.engine.threads, c.isa = s.engine.isa, c.log = b.log, c.target_fps = target_fps;
  c.layout = s.engine.layout;
  c.render_nice = render_nice;
  bench::BenchResult info;
  info.cpu = bench::cpu_model();
  info.threads = s.engine.threads > 0 ? s.engine.threads : Renderer().max_threads();
  info.isa = s.engine.isa == Isa::automatic ? best_isa() : s.engine.isa;
  const std::vector<bench::InteractiveResult> r = bench::run_interactive_bench(c);
  if (json) {
    Json j = bench::to_json(info);
    j.set("interactive", bench::interactive_json(r));
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", bench::format_interactive_text(r).c_str());
  }
  return 0;
}

}  // namespace

int cmd_bench(const std::vector<std::string>& argv) {
  cli::Parser p("tauview bench", "[options]");
  bench::BenchConfig c;
  bool json = false;
  std::optional<std::string> report;
  // Every option that render also has reads into the one settings model (settings.h), from the
  // bench's preset (bench::bench_settings(): elevation 20, threshold 32, both layouts); the
  // bench renders every method and d, so --method and --step are not among them.
  Settings& set = c.settings;
  bool interactive = false, threshold_given = false;
  double target_fps = 30;
  int render_nice = ui::kViewerRenderNice;
  p.option("--scene", "S", "table1 (default) | large | all | interactive (the viewer's render loop, docs/viewer.md)",
           [&](const std::string& v) {
             interactive = v == "interactive";
             if (interactive) return;
             if (v != "table1" && v != "large" && v != "all")
               throw Error("--scene: expected table1, large, all or interactive, got '" + v + "'");
             c.scenes = v;
           });
  p.option("--target-fps", "FPS", "interactive scene: the governor's target, 15 | 30 (default) | 60",
           [&](const std::string& v) {
             target_fps = cli::to_double(v, "target-fps");
             if (target_fps != 15 && target_fps != 30 && target_fps != 60) throw Error("--target-fps must be 15, 30 or 60");
           });
  p.option("--render-nice", "N", "interactive scene: the render threads' nice increment, 0-19 (default the viewer's, " +
               std::to_string(ui::kViewerRenderNice) + "; 0 = the driving thread's priority)",
           [&](const std::string& v) {
             render_nice = cli::to_int(v, "render-nice");
             if (render_nice < 0 || render_nice > 19) throw Error("--render-nice must be in 0..19");
           });
  p.option("--volume", "VOLUME", "volume of the table1 scene (default ../shared/data/neghip_64x64x64_uint8.raw)",
           [&](const std::string& v) { set.volume = v; });
  p.option("--tf", "FILE", "transfer function of the table1 scene (default ../shared/tf/table1.json)",
           [&](const std::string& v) { set.tf_path = v, set.tf.reset(); });
  p.option("--size", "WxH", "image size W or WxH (default 256; large scene 512)",
           [&](const std::string& v) { c.size = cli::to_size(v, "size"); });
  p.option("--views", "N", "views in the orbit (default 16)", [&](const std::string& v) {
    c.views = cli::to_int(v, "views");
    if (c.views < 1 || c.views > 360) throw Error("--views must be between 1 and 360");
  });
  p.option("--orbit-deg", "DEG", "total azimuth arc of the orbit in degrees (default 360)", [&](const std::string& v) {
    c.orbit_deg = cli::to_double(v, "orbit-deg");
    if (!(c.orbit_deg >= 0 && c.orbit_deg <= 3600)) throw Error("--orbit-deg must be between 0 and 3600");
  });
  p.option("--reps", "N", "repetitions of the orbit per variant (default 5)", [&](const std::string& v) {
    c.reps = cli::to_int(v, "reps");
    if (c.reps < 1 || c.reps > 1000) throw Error("--reps must be between 1 and 1000");
  });
  p.option("--threshold", "T", "skip segments with s_max below this data value (default 32, 0 = off)",
           [&](const std::string& v) {
             set.scene.threshold = cli::read_threshold(v);
             threshold_given = true;
           });
  p.option("--ert", "E", "early ray termination translucency (default 0.004)",
           [&](const std::string& v) { set.engine.ert = cli::read_ert(v); });
  p.option("--reference-step", "S", "ground-truth sub-step in grid units (default 0.0625; large scene 0.125)",
           [&](const std::string& v) {
             c.reference_step = cli::to_double(v, "reference-step");
             if (!(c.reference_step >= 1.0 / 256 && c.reference_step <= 1))
               throw Error("--reference-step must be between 1/256 and 1");
             c.large_reference_step = c.reference_step;
           });
  p.option("--table-size", "N", "summed and point table entries of every row: 256 (default) | 1024 | 4096",
           [&](const std::string& v) { set.scene.table_size = cli::read_table_size(v); });
  p.flag("--json", "print one JSON object on stdout instead of the tables", [&] { json = true; });
  p.option("--report", "DIR", "write table1.md, figure4.png, error maps, tradeoff.png/.csv to DIR",
           [&](const std::string& v) { report = v; });
  p.flag("--no-sweep", "skip the d sweep (trade-off curve)", [&] { c.sweep = false; });
  p.flag("--quiet", "no progress lines on stderr", [&] { c.log = nullptr; });
  cli::add_volume_options(p, set);
  cli::add_camera_options(p, set);
  cli::add_shading_options(p, set);
  p.option("--threads", "N", "render threads (default: all cores)",
           [&](const std::string& v) { set.engine.threads = cli::read_threads(v); });
  p.option("--isa", "ISA", "scalar | sse4 | avx2 | avx512 | auto (default auto = best available)",
           [&](const std::string& v) { set.engine.isa = parse_isa(v); });
  p.option("--layout", "L", "voxel layout: plain | redundant | both (default both)", [&](const std::string& v) {
    if (v == "both") set.engine.layout.reset();
    else set.engine.layout = parse_layout(v);
  });
  // --session FILE: its volume, read options, TF, threshold, ERT, zoom, fov, projection and table
  // size become the table1 scene's (explicit options still win); its method, d and orientation
  // do not apply (the bench renders every method and d over an orbit).
  p.on_session([&](const Settings& s) {
    set.volume = s.volume, set.tf = s.tf, set.tf_path = s.tf_path;
    set.engine.ert = s.engine.ert, set.scene.table_size = s.scene.table_size;
    if (s.scene.threshold) set.scene.threshold = s.scene.threshold;  // a session without one keeps the bench's 32
  });
  if (!p.parse(argv)) return 0;
  if (!p.positional.empty())
    throw Error("bench takes no positional arguments (use --volume), got '" + p.positional[0] + "'");
  if (interactive) return run_interactive(c, threshold_given && set.scene.threshold, target_fps, render_nice, json);
  if (report) {
    std::error_code ec;
    std::filesystem::create_directories(*report, ec);
    if (ec || !std::filesystem::is_directory(*report)) throw Error("--report: cannot create directory '" + *report + "'");
  }

  bench::BenchResult r = bench::run_bench(c);
  if (json) std::printf("%s\n", bench::to_json(r).dump(2).c_str());
  else std::printf("%s", bench::format_text(r).c_str());
  if (report) {
    report::write_bench_report(*report, r);
    if (c.log) std::fprintf(c.log, "bench: report written to %s\n", report->c_str());
  }
  return 0;
}

}  // namespace tauview
