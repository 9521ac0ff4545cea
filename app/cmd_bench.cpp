// tauview bench [options]: the paper's Table 1 on this machine (see docs/bench.md).
#include <cstdio>
#include <filesystem>

#include "bench.h"
#include "bench_interactive.h"
#include "cli.h"
#include "commands.h"
#include "error.h"
#include "report/bench_report.h"

namespace tauview {

namespace {

std::vector<cli::OptionSpec> bench_spec() {
  return cli::concat(
      {{{"scene", true, "table1 (default) | large | all | interactive (the viewer's render loop, docs/viewer.md)"},
        {"volume", true, "volume of the table1 scene (default ../shared/data/neghip_64x64x64_uint8.raw)"},
        {"tf", true, "transfer function of the table1 scene (default ../shared/tf/table1.json)"},
        {"size", true, "image size W or WxH (default 256; large scene 512)"},
        {"views", true, "views in the orbit (default 16)"},
        {"orbit-deg", true, "total azimuth arc of the orbit in degrees (default 360)"},
        {"reps", true, "repetitions of the orbit per variant (default 5)"},
        {"threshold", true, "skip segments with s_max below this data value (default 32, 0 = off)"},
        {"ert", true, "early ray termination translucency (default 0.004)"},
        {"reference-step", true, "ground-truth sub-step in grid units (default 0.0625; large scene 0.125)"},
        {"table-size", true, "summed and point table entries of every row: 256 (default) | 1024 | 4096"},
        {"json", false, "print one JSON object on stdout instead of the tables"},
        {"report", true, "write table1.md, figure4.png, error maps, tradeoff.png/.csv to DIR"},
        {"no-sweep", false, "skip the d sweep (trade-off curve)"},
        {"quiet", false, "no progress lines on stderr"},
        {"help", false, "show this help"}},
       cli::volume_options(), cli::camera_options(),
       {{"threads", true, "render threads (default: all cores)"},
        {"isa", true, "scalar | sse4 | avx2 | avx512 | auto (default auto = best available)"},
        {"layout", true, "voxel layout: plain | redundant | both (default both)"}}});
}

// --scene interactive (app/bench_interactive.h): its own runner; --volume [--tf, --threshold]
// replaces the four volumes, --size the view.
int run_interactive(const cli::Args& a) {
  bench::InteractiveConfig c;
  if (auto v = a.get("volume")) {
    bench::InteractiveVolume iv;
    iv.name = std::filesystem::path(*v).filename().string();
    iv.path = *v;
    iv.raw = cli::read_raw_options(a);
    iv.tf = a.get("tf");
    if (auto t = a.get("threshold"); t && cli::to_double(*t, "threshold") != 0) iv.threshold = cli::to_double(*t, "threshold");
    c.volumes.push_back(iv);
  }
  if (auto v = a.get("size")) c.size = cli::to_size(*v, "size");
  if (auto v = a.get("threads")) {
    c.threads = cli::to_int(*v, "threads");
    if (c.threads < 1 || c.threads > 1024) throw Error("--threads must be between 1 and 1024");
  }
  if (auto v = a.get("isa")) c.isa = parse_isa(*v);
  if (auto v = a.get("layout"); v && *v != "both") c.layout = parse_layout(*v);
  if (a.has("quiet")) c.log = nullptr;
  bench::BenchResult info;
  info.cpu = bench::cpu_model();
  info.threads = c.threads > 0 ? c.threads : Renderer().max_threads();
  info.isa = c.isa == Isa::automatic ? best_isa() : c.isa;
  const std::vector<bench::InteractiveResult> r = bench::run_interactive_bench(c);
  if (a.has("json")) {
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
  auto spec = bench_spec();
  cli::Args a = cli::parse(argv, spec);
  if (a.has("help")) {
    std::printf("usage: tauview bench [options]\n%s", cli::usage_lines(spec).c_str());
    return 0;
  }
  bench::BenchConfig c;
  // --session FILE: its volume (unless --volume), read options, TF (unless --tf), threshold,
  // ERT, zoom, fov, projection and table size become the table1 scene's; its method, d and
  // orientation do not apply (the bench renders every method and d over an orbit).
  if (a.session) {
    if (!a.positional.empty() && a.positional[0] == a.session->volume && a.positional.size() == 1) {
      if (!a.has("volume")) c.volume = a.positional[0];
      a.positional.clear();
    }
    if (!a.has("tf")) c.tf_value = a.session->tf;
  }
  if (!a.positional.empty()) throw Error("bench takes no positional arguments (use --volume), got '" + a.positional[0] + "'");
  if (auto v = a.get("scene")) {
    if (*v == "interactive") return run_interactive(a);
    if (*v != "table1" && *v != "large" && *v != "all")
      throw Error("--scene: expected table1, large, all or interactive, got '" + *v + "'");
    c.scenes = *v;
  }
  if (auto v = a.get("volume")) c.volume = v;
  c.raw = cli::read_raw_options(a);
  c.tf = a.get("tf");
  if (auto v = a.get("table-size")) {
    c.table_size = cli::to_int(*v, "table-size");
    if (c.table_size != 256 && c.table_size != 1024 && c.table_size != 4096)
      throw Error("--table-size must be 256, 1024 or 4096");
  }
  if (auto v = a.get("size")) c.size = cli::to_size(*v, "size");
  if (auto v = a.get("views")) {
    c.views = cli::to_int(*v, "views");
    if (c.views < 1 || c.views > 360) throw Error("--views must be between 1 and 360");
  }
  if (auto v = a.get("orbit-deg")) {
    c.orbit_deg = cli::to_double(*v, "orbit-deg");
    if (!(c.orbit_deg >= 0 && c.orbit_deg <= 3600)) throw Error("--orbit-deg must be between 0 and 3600");
  }
  if (auto v = a.get("reps")) {
    c.reps = cli::to_int(*v, "reps");
    if (c.reps < 1 || c.reps > 1000) throw Error("--reps must be between 1 and 1000");
  }
  if (auto v = a.get("threshold")) {
    double t = cli::to_double(*v, "threshold");
    c.threshold = t != 0 ? std::optional<double>(t) : std::nullopt;
  }
  if (auto v = a.get("ert")) {
    double e = cli::to_double(*v, "ert");
    if (!(e >= 0 && e < 1)) throw Error("--ert must be in [0, 1)");
    c.ert = float(e);
  }
  // The bench's camera defaults differ from render's (elevation 20); read_orbit sees only the
  // options given.
  OrbitParams o = cli::read_orbit(a);
  c.orbit.azimuth_deg = a.has("azimuth") ? o.azimuth_deg : 0;
  c.orbit.elevation_deg = a.has("elevation") ? o.elevation_deg : 20;
  c.orbit.zoom = o.zoom, c.orbit.fov_deg = o.fov_deg, c.orbit.ortho = o.ortho;
  if (auto v = a.get("threads")) {
    c.threads = cli::to_int(*v, "threads");
    if (c.threads < 1 || c.threads > 1024) throw Error("--threads must be between 1 and 1024");
  }
  if (auto v = a.get("isa")) c.isa = parse_isa(*v);
  if (auto v = a.get("layout")) {
    if (*v == "both") c.layouts = {Layout::plain, Layout::redundant};
    else c.layouts = {parse_layout(*v)};
  }
  if (auto v = a.get("reference-step")) {
    c.reference_step = cli::to_double(*v, "reference-step");
    if (!(c.reference_step >= 1.0 / 256 && c.reference_step <= 1)) throw Error("--reference-step must be between 1/256 and 1");
    c.large_reference_step = c.reference_step;
  }
  c.sweep = !a.has("no-sweep");
  const bool json = a.has("json");
  if (a.has("quiet")) c.log = nullptr;
  std::optional<std::string> report = a.get("report");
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
