// `tauview bench` output: the JSON object, the text tables and the Markdown report text
// (split from bench.cpp, which sets up the scenes and times them).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "bench.h"
#include "session.h"

namespace tauview::bench {

// [SECTION] Output: JSON, text, Markdown

namespace {

Json num_or_null(std::optional<double> v) {
  return v && std::isfinite(*v) ? Json::number(*v) : Json();
}

std::string method_label(Method m, double d) { return std::string(method_name(m)) + " d=" + fmt("%g", d); }

}  // namespace

Json to_json(const BenchResult& r) {
  Json j = Json::object();
  j.set("cpu", Json::string(r.cpu));
  j.set("threads", Json::number(r.threads));
  j.set("isa", Json::string(isa_name(r.isa)));
  j.set("load_before", Json::string(r.load_before));
  j.set("load_after", Json::string(r.load_after));
  Json rows = Json::array();
  Json scenes = Json::array();
  const Json lighting = shading_to_json(r.shading);
  for (auto& s : r.scenes) {
    for (auto& row : s.rows) {
      Json o = Json::object();
      o.set("scene", Json::string(row.scene));
      o.set("method", Json::string(method_name(row.method)));
      o.set("step", Json::number(row.step));
      o.set("ess", Json::boolean(row.ess));
      o.set("layout", Json::string(layout_name(row.layout)));
      o.set("isa", Json::string(isa_name(row.isa)));
      o.set("median_ms", Json::number(row.median_ms));
      o.set("min_ms", Json::number(row.min_ms));
      o.set("max_ms", Json::number(row.max_ms));
      o.set("fps", Json::number(row.fps()));
      o.set("samples", Json::number(row.samples));
      o.set("msamples_per_s", Json::number(row.msamples_per_s()));
      o.set("nominal_samples", Json::number(row.nominal));
      o.set("ns_per_nominal_sample", Json::number(row.ns_per_nominal()));
      o.set("paper_fps", row.paper_fps > 0 ? Json::number(row.paper_fps) : Json());
      o.set("rmse", num_or_null(row.rmse));
      o.set("psnr", row.rmse ? num_or_null(psnr(*row.rmse)) : Json());
      // The lighting columns are the session's "shading" object (one JSON form), flat, with
      // "on" and "segments" named "shade" and "segment_lighting".
      for (const auto& [key, value] : lighting.members())
        o.set(key == "on" ? "shade" : key == "segments" ? "segment_lighting" : key, value);
      o.set("unshaded_median_ms", num_or_null(row.unshaded_ms));
      o.set("shaded_over_unshaded", row.unshaded_ms ? num_or_null(row.median_ms / *row.unshaded_ms) : Json());
      rows.push(std::move(o));
    }
    Json sj = Json::object();
    sj.set("scene", Json::string(s.name));
    sj.set("volume", Json::string(s.volume_desc));
    sj.set("tf", Json::string(s.tf_desc));
    sj.set("camera", Json::string(s.camera_desc));
    sj.set("gradient_bytes", Json::number(double(s.gradient_bytes)));
    sj.set("gradient_ms", Json::number(s.gradient_ms));
    sj.set("width", Json::number(s.width));
    sj.set("height", Json::number(s.height));
    sj.set("views", Json::number(s.views));
    sj.set("reference_views", Json::number(s.reference_views));
    sj.set("reference_step", Json::number(s.reference_step));
    sj.set("threshold", num_or_null(s.threshold));
    sj.set("ert", Json::number(s.ert));
    sj.set("table_size", Json::number(s.table_size));
    sj.set("plain_bytes", Json::number(double(s.plain_bytes)));
    sj.set("redundant_bytes", Json::number(double(s.redundant_bytes)));
    Json notes = Json::array();
    for (auto& n : s.notes) notes.push(Json::string(n));
    sj.set("notes", std::move(notes));
    if (s.tf_cost) {
      Json t = Json::object();
      t.set("bake_us", Json::number(s.tf_cost->bake_us));
      t.set("classify_macrocells_us", Json::number(s.tf_cost->classify_us));
      t.set("preint_full_table_ms", Json::number(s.tf_cost->full_ms));
      t.set("preint_full_table_1024_ms", Json::number(s.tf_cost->full_1024_ms));
      t.set("preint_full_table_4096_ms", Json::number(s.tf_cost->full_4096_ms));
      t.set("preint_full_lit_bake_ms", Json::number(s.tf_cost->lit_full_bake_ms));
      sj.set("tf_change", std::move(t));
    }
    if (s.ratios) {
      const auto& q = *s.ratios;
      Json t = Json::object();
      t.set("method", Json::string(method_name(q.method)));
      t.set("step", Json::number(q.step));
      t.set("scalar_noess_1thread_ms", Json::number(q.scalar_noess_ms));
      t.set("scalar_ess_1thread_ms", Json::number(q.scalar_ess_ms));
      t.set("best_1thread_ms", Json::number(q.best_ms));
      t.set("best_isa", Json::string(isa_name(q.best_isa)));
      t.set("best_layout", Json::string(layout_name(q.best_layout)));
      t.set("best_all_threads_ms", Json::number(q.best_threads_ms));
      t.set("speedup_vs_scalar_noess", Json::number(q.scalar_noess_ms / q.best_ms));
      t.set("speedup_vs_scalar_ess", Json::number(q.scalar_ess_ms / q.best_ms));
      Json per = Json::object();
      for (auto& [i, ms] : q.per_isa_ms) per.set(isa_name(i), Json::number(ms));
      t.set("per_isa_all_threads_ms", std::move(per));
      sj.set("speed_ratios", std::move(t));
    }
    if (s.claim.measured) {
      const auto& cl = s.claim;
      Json t = Json::object();
      t.set("standard_0.45_rmse", Json::number(cl.standard_rmse));
      t.set("preint_0.9_rmse", Json::number(cl.preint_rmse));
      t.set("standard_0.45_ms", Json::number(cl.standard_ms));
      t.set("preint_0.9_ms", Json::number(cl.preint_ms));
      t.set("quality_holds", Json::boolean(cl.quality_holds));
      t.set("speed_holds", Json::boolean(cl.speed_holds));
      if (cl.fastest_found) {
        t.set("fastest_method", Json::string(method_name(cl.fastest.method)));
        t.set("fastest_step", Json::number(cl.fastest.step));
        t.set("fastest_ms", Json::number(cl.fastest.median_ms));
        t.set("fastest_rmse", Json::number(cl.fastest.rmse));
      }
      sj.set("claim", std::move(t));
    }
    Json ts = Json::array();
    for (auto& p : s.table_sizes) {
      Json o = Json::object();
      o.set("method", Json::string(method_name(p.method)));
      o.set("size", Json::number(p.size));
      o.set("bytes", Json::number(double(p.bytes)));
      o.set("median_ms", Json::number(p.median_ms));
      o.set("rmse", Json::number(p.rmse));
      ts.push(std::move(o));
    }
    sj.set("table_sizes", std::move(ts));
    Json sw = Json::array();
    for (auto& p : s.sweep) {
      Json o = Json::object();
      o.set("method", Json::string(method_name(p.method)));
      o.set("step", Json::number(p.step));
      o.set("median_ms", Json::number(p.median_ms));
      o.set("rmse", Json::number(p.rmse));
      sw.push(std::move(o));
    }
    sj.set("sweep", std::move(sw));
    scenes.push(std::move(sj));
  }
  j.set("rows", std::move(rows));
  j.set("scenes", std::move(scenes));
  return j;
}

namespace {

// A table: markdown (| a | b |) or text columns padded to their widths; the first `left`
// columns are left-aligned, the rest right-aligned.
std::string grid(const std::vector<std::string>& hdr, const std::vector<std::vector<std::string>>& cells, bool markdown,
                 size_t left) {
  std::ostringstream o;
  const size_t nc = hdr.size();
  if (markdown) {
    for (size_t i = 0; i < nc; ++i) o << "| " << hdr[i] << " ";
    o << "|\n";
    for (size_t i = 0; i < nc; ++i) o << (i < left ? "|---" : "|---:");
    o << "|\n";
    for (auto& row : cells) {
      for (auto& cell : row) o << "| " << cell << " ";
      o << "|\n";
    }
    return o.str();
  }
  std::vector<size_t> w(nc);
  for (size_t i = 0; i < nc; ++i) w[i] = hdr[i].size();
  for (auto& row : cells)
    for (size_t i = 0; i < nc; ++i) w[i] = std::max(w[i], row[i].size());
  auto line = [&](const std::vector<std::string>& row) {
    for (size_t i = 0; i < nc; ++i) {
      const std::string& cell = row[i];
      if (i < left) o << cell << std::string(w[i] - cell.size(), ' ');
      else o << std::string(w[i] - cell.size(), ' ') << cell;
      o << (i + 1 < nc ? "  " : "\n");
    }
  };
  line(hdr);
  for (auto& row : cells) line(row);
  return o.str();
}

std::string table_text(const SceneResult& s, bool markdown) {
  std::ostringstream o;
  const char* hdr[] = {"row",  "method",   "d",        "ess",    "layout", "isa",      "median ms", "min ms",
                       "max ms", "fps",    "samples",  "Msamples/s", "nominal", "ns/nominal", "paper fps",
                       "speed-up", "RMSE", "PSNR dB"};
  std::vector<std::vector<std::string>> cells;
  for (auto& r : s.rows) {
    cells.push_back({r.letter ? std::string(1, r.letter) : "-", method_name(r.method), fmt("%g", r.step),
                     r.ess ? "on" : "off", layout_name(r.layout), isa_name(r.isa), fmt("%.3f", r.median_ms),
                     fmt("%.3f", r.min_ms), fmt("%.3f", r.max_ms), fmt("%.0f", r.fps()), fmt("%.0f", r.samples),
                     fmt("%.0f", r.msamples_per_s()), fmt("%.0f", r.nominal), fmt("%.3f", r.ns_per_nominal()),
                     r.paper_fps > 0 ? fmt("%g", r.paper_fps) : "-",
                     r.paper_fps > 0 ? fmt("%.0fx", r.fps() / r.paper_fps) : "-",
                     r.rmse ? fmt("%.5f", *r.rmse) : "-", r.rmse ? format_psnr(psnr(*r.rmse)) : "-"});
  }
  o << grid(std::vector<std::string>(std::begin(hdr), std::end(hdr)), cells, markdown, 6);
  return o.str();
}

std::string extras_text(const SceneResult& s, const std::string& bullet) {
  std::ostringstream o;
  if (s.redundant_bytes)
    o << bullet << "memory: plain layout " << fmt("%.2f", s.plain_bytes / 1048576.0) << " MiB, redundant layout "
      << fmt("%.2f", s.redundant_bytes / 1048576.0) << " MiB\n";
  else
    o << bullet << "memory: plain layout " << fmt("%.2f", s.plain_bytes / 1048576.0) << " MiB\n";
  if (s.tf_cost)
    o << bullet << "TF change: bake() " << fmt("%.1f", s.tf_cost->bake_us) << " us, classify_macrocells "
      << fmt("%.1f", s.tf_cost->classify_us) << " us, preint-full's 2D table "
      << fmt("%.3f", s.tf_cost->full_ms) << " ms (1024 entries " << fmt("%.1f", s.tf_cost->full_1024_ms)
      << " ms, 4096 " << fmt("%.0f", s.tf_cost->full_4096_ms) << " ms), shaded preint-full's whole bake "
      << fmt("%.2f", s.tf_cost->lit_full_bake_ms) << " ms (medians)\n";
  if (s.ratios) {
    const auto& q = *s.ratios;
    o << bullet << "one thread, " << method_name(q.method) << " d=" << fmt("%g", q.step) << ": best ("
      << isa_name(q.best_isa) << ", " << layout_name(q.best_layout) << ", ESS) " << fmt("%.3f", q.best_ms)
      << " ms; scalar no ESS " << fmt("%.3f", q.scalar_noess_ms) << " ms (" << fmt("%.2fx", q.scalar_noess_ms / q.best_ms)
      << "); scalar with ESS " << fmt("%.3f", q.scalar_ess_ms) << " ms (" << fmt("%.2fx", q.scalar_ess_ms / q.best_ms)
      << "); best on all threads " << fmt("%.3f", q.best_threads_ms) << " ms ("
      << fmt("%.2fx", q.scalar_noess_ms / q.best_threads_ms) << " vs one-thread scalar no ESS)\n";
    if (!q.per_isa_ms.empty()) {
      o << bullet << "per ISA, " << method_name(q.method) << " d=" << fmt("%g", q.step) << ", ESS, plain, all threads:";
      for (auto& [i, ms] : q.per_isa_ms) o << " " << isa_name(i) << " " << fmt("%.3f", ms) << " ms;";
      o << "\n";
    }
  }
  if (!s.table_sizes.empty() && s.ratios)
    for (Method m : {Method::standard, Method::preint}) {
      o << bullet << "table size, " << method_name(m) << " d=" << fmt("%g", s.ratios->step) << " (ESS, faster layout):";
      for (auto& p : s.table_sizes)
        if (p.method == m)
          o << " " << p.size << " entries (" << p.bytes / 1024 << " KiB) " << fmt("%.3f", p.median_ms)
            << " ms, RMSE " << fmt("%.5f", p.rmse) << ";";
      o << "\n";
    }
  if (s.claim.measured) {
    const auto& cl = s.claim;
    o << bullet << "paper's claim: preint d=0.9 RMSE " << fmt("%.5f", cl.preint_rmse)
      << (cl.quality_holds ? " <= " : " > ") << "standard d=0.45 RMSE " << fmt("%.5f", cl.standard_rmse) << "; "
      << fmt("%.3f", cl.preint_ms) << " ms vs " << fmt("%.3f", cl.standard_ms) << " ms ("
      << fmt("%.2fx", cl.standard_ms / cl.preint_ms) << " faster, needs >= 2x): "
      << (cl.quality_holds && cl.speed_holds ? "HOLDS" : "DOES NOT HOLD")
      << (cl.quality_holds ? "" : " (quality)") << (cl.speed_holds ? "" : " (speed)") << "\n";
    o << bullet << "RMSE at d=0.9 (standard at d=0.45: " << fmt("%.5f", cl.standard_rmse) << "):";
    for (Method m : {Method::standard, Method::preint, Method::preint_simple, Method::preint_exact, Method::preint_full})
      for (auto& r : s.rows)
        if (r.method == m && same_step(r.step, 0.9) && r.ess && r.rmse) {
          o << " " << method_name(m) << " " << fmt("%.5f", *r.rmse) << (*r.rmse <= cl.standard_rmse ? " (<=)" : "") << ";";
          break;
        }
    o << "\n";
    if (cl.fastest_found)
      o << bullet << "fastest at standard-d=0.45 quality (d sweep): " << method_label(cl.fastest.method, cl.fastest.step)
        << ", " << fmt("%.3f", cl.fastest.median_ms) << " ms, RMSE " << fmt("%.5f", cl.fastest.rmse) << "\n";
  }
  return o.str();
}

// The targets next to what was measured (reported, never asserted).
std::string targets_text(const SceneResult& s, const std::string& bullet) {
  std::ostringstream o;
  auto best = [&](Method m, double d) -> const Row* {
    const Row* b = nullptr;
    for (auto& r : s.rows)
      if (r.method == m && same_step(r.step, d) && (!b || r.median_ms < b->median_ms)) b = &r;
    return b;
  };
  auto variant = [](const Row& r) {
    return std::string(isa_name(r.isa)) + ", " + layout_name(r.layout) + ", ESS " + (r.ess ? "on" : "off");
  };
  if (s.name == "table1") {
    if (const Row* r = best(Method::preint, 0.9))
      o << bullet << "target: preint d=0.9 >= 1000 fps; measured " << fmt("%.0f", r->fps()) << " fps (" << variant(*r)
        << ")\n";
    double worst = 0;
    char worst_letter = 0;
    for (auto& r : s.rows) {
      if (!r.letter) continue;
      const Row* b = best(r.method, r.step);
      double x = b->fps() / r.paper_fps;
      if (!worst_letter || x < worst) worst = x, worst_letter = r.letter;
    }
    if (worst_letter)
      o << bullet << "target: every Table 1 row >= 100x the paper; slowest row " << worst_letter << " at "
        << fmt("%.0f", worst) << "x\n";
    // VTK's figures are constants, not measured by this run: quoted from shared/PERFORMANCE.md
    // (VTK 9.1's CPU raycaster on this scene on the project's 2-core Zen 4 machine, quoted here
    // since 2026-12-12), and only for the default scene they were measured on.
    const bool default_scene = s.width == 256 && s.height == 256 && s.volume_desc.find("neghip") != std::string::npos;
    for (double d : {0.45, 0.9})
      if (const Row* r = best(Method::standard, d); r && default_scene)
        o << bullet << "for scale (not measured by this run): VTK 9.1 CPU raycaster ~"
          << (d < 0.5 ? "74 fps, 4.1" : "94 fps, 6.3") << " ns/nominal sample at d=" << fmt("%g", d)
          << " as quoted in shared/PERFORMANCE.md (measured separately, quoted since 2026-12-12); standard here "
          << fmt("%.0f", r->fps()) << " fps, " << fmt("%.3f", r->ns_per_nominal()) << " ns/nominal ("
          << fmt("%.1f", r->fps() / (d < 0.5 ? 74 : 94)) << "x the quoted figure, target >= 10x)\n";
    if (s.ratios)
      o << bullet << "target: best ISA >= 8x scalar without ESS on one thread; measured "
        << fmt("%.2f", s.ratios->scalar_noess_ms / s.ratios->best_ms) << "x\n";
  } else if (s.name == "large") {
    if (const Row* r = best(Method::preint, 0.5))
      o << bullet << "target: large scene >= 60 fps (VTK ~7 fps, 3.1 ns/nominal: a constant from the performance "
        << "issue, quoted since 2026-12-12, not measured by this run); preint d=0.5 measured "
        << fmt("%.0f", r->fps()) << " fps, " << fmt("%.3f", r->ns_per_nominal()) << " ns/nominal (" << variant(*r)
        << ")\n";
  }
  return o.str();
}

// Shaded runs: every row and the reference are lit. The rows that have an unlit twin
// (standard, preint, preint-full with ESS), the faster layout of each: shaded against unshaded
// time, RMSE against the shaded reference; the gradients' memory and precomputation; the
// issue's shading targets (reported, never asserted).
std::string shading_text(const BenchResult& res, const SceneResult& s, bool markdown, const std::string& bullet) {
  if (!res.shading.on) return "";
  const Shading& sh = res.shading;
  std::ostringstream o;
  o << bullet << "shaded: ambient " << fmt("%g", sh.ambient) << ", diffuse " << fmt("%g", sh.diffuse) << ", specular "
    << fmt("%g", sh.specular) << ", power " << fmt("%g", sh.specular_power) << ", light " << light_name(sh)
    << ", segments " << segment_lighting_name(sh.segments) << ", gradient opacity " << gradient_opacity_name(sh)
    << "; every row and the reference lit (RMSE against the shaded reference)\n";
  o << bullet << "gradients: " << fmt("%.2f", s.gradient_bytes / 1048576.0) << " MiB"
    << (s.plain_bytes ? " (" + fmt("%.1f", double(s.gradient_bytes) / double(s.plain_bytes)) + "x the plain layout)" : "")
    << ", precomputed in "
    << fmt("%.1f", s.gradient_ms) << " ms (once per volume, on its first shaded frame)\n";
  std::vector<const Row*> shown;
  for (auto& r : s.rows) {
    if (!r.unshaded_ms) continue;
    auto same = std::find_if(shown.begin(), shown.end(), [&](const Row* q) { return q->method == r.method && same_step(q->step, r.step); });
    if (same == shown.end()) shown.push_back(&r);
    else if (r.median_ms < (*same)->median_ms) *same = &r;
  }
  if (shown.empty()) return o.str();
  std::vector<std::vector<std::string>> cells;
  for (const Row* r : shown)
    cells.push_back({method_name(r->method), fmt("%g", r->step), layout_name(r->layout), fmt("%.3f", r->median_ms),
                     fmt("%.0f", r->fps()), fmt("%.3f", *r->unshaded_ms), fmt("%.0f", 1000.0 / *r->unshaded_ms),
                     fmt("%.2fx", r->median_ms / *r->unshaded_ms), r->rmse ? fmt("%.5f", *r->rmse) : "-"});
  o << "\n"
    << grid({"method", "d", "layout", "shaded ms", "fps", "unshaded ms", "unshaded fps", "shaded/unshaded", "RMSE (shaded ref)"},
            cells, markdown, 3)
    << "\n";
  auto find = [&](Method m, double d) -> const Row* {
    for (const Row* r : shown)
      if (r->method == m && same_step(r->step, d)) return r;
    return nullptr;
  };
  if (s.name == "table1") {
    if (const Row* r = find(Method::preint_full, 0.9)) {
      o << bullet << "target: shaded preint-full d=0.9 >= 600 fps; measured " << fmt("%.0f", r->fps()) << " fps\n";
      o << bullet << "target: shaded/unshaded <= 1.6x (preint-full d=0.9); measured "
        << fmt("%.2fx", r->median_ms / *r->unshaded_ms) << "\n";
    }
  } else if (s.name == "large") {
    for (Method m : {Method::standard, Method::preint, Method::preint_full})
      for (double d : large_scene_rows(true).steps)
        if (const Row* r = find(m, d))
          o << bullet << "target: large scene shaded >= 40 fps; " << method_name(m) << " d=" << fmt("%g", d)
            << " measured " << fmt("%.0f", r->fps()) << " fps\n";
  }
  return o.str();
}

std::string scene_header(const SceneResult& s, const std::string& bullet) {
  std::ostringstream o;
  o << bullet << "volume: " << s.volume_desc << "\n" << bullet << "transfer function: " << s.tf_desc << "\n";
  o << bullet << "image " << s.width << "x" << s.height << ", camera: " << s.camera_desc << "\n";
  o << bullet << "reference: " << s.reference_views << " view(s), sub-step " << fmt("%g", s.reference_step)
    << " grid units; RMSE over RGB composited over black\n";
  o << bullet << "threshold " << (s.threshold ? fmt("%g", *s.threshold) : std::string("off")) << ", ERT "
    << fmt("%g", s.ert) << ", table size " << s.table_size << (s.table_size != 256 ? " (preint-full: 256)" : "") << "\n";
  for (auto& n : s.notes) o << bullet << "note: " << n << "\n";
  return o.str();
}

}  // namespace

std::string format_text(const BenchResult& r) {
  std::ostringstream o;
  o << "tauview bench: CPU " << r.cpu << ", " << r.threads << " threads, ISA " << isa_name(r.isa)
    << "; load average before " << r.load_before << ", after " << r.load_after << "\n";
  for (auto& s : r.scenes) {
    o << "\nscene " << s.name << "\n" << scene_header(s, "  ") << "\n" << table_text(s, false) << "\n"
      << extras_text(s, "  ") << targets_text(s, "  ") << shading_text(r, s, false, "  ");
  }
  return o.str();
}

std::string format_markdown(const BenchResult& r) {
  std::ostringstream o;
  o << "# tauview bench\n\nCPU: " << r.cpu << "; threads: " << r.threads << "; ISA: " << isa_name(r.isa)
    << "; load average (1/5/15 min) before " << r.load_before << ", after " << r.load_after << "\n";
  for (auto& s : r.scenes) {
    o << "\n## Scene " << s.name << "\n\n" << scene_header(s, "- ") << "\n" << table_text(s, true) << "\n"
      << extras_text(s, "- ") << targets_text(s, "- ") << shading_text(r, s, true, "- ");
  }
  return o.str();
}

}  // namespace tauview::bench
