// [SECTION] Helpers: statistics, shared-data lookup, metrics
// [SECTION] Scene set-up (table1, large)
// [SECTION] Timing: interleaved variants
// [SECTION] run_bench
// (Output: JSON, text and Markdown are in bench_output.cpp.)
#include "bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>

#include "error.h"
#include "prepared_volume.h"
#include "transfer_function.h"

#ifndef TAUVIEW_SHARED_DIR
#define TAUVIEW_SHARED_DIR ""
#endif

namespace tauview::bench {

// [SECTION] Helpers: statistics, shared-data lookup, metrics

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// The first existing "<dir>/<rel>" over the candidate shared directories, or "".
std::string find_shared_file(const std::optional<std::string>& shared_dir, const std::string& rel) {
  std::vector<std::string> dirs;
  if (shared_dir) dirs.push_back(*shared_dir);
  dirs.push_back("../shared");
  if (std::string(TAUVIEW_SHARED_DIR).size()) dirs.push_back(TAUVIEW_SHARED_DIR);
  for (auto& d : dirs) {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::path(d) / rel;
    if (std::filesystem::is_regular_file(p, ec)) return std::filesystem::weakly_canonical(p, ec).string();
  }
  return "";
}

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}


void logf(const BenchConfig& c, const std::string& s) {
  static const Clock::time_point start = Clock::now();
  if (c.log) std::fprintf(c.log, "bench: [%6.1f s] %s\n", ms_since(start) / 1e3, s.c_str());
}

std::string find_shared(const BenchConfig& c, const std::string& rel) { return find_shared_file(c.shared_dir, rel); }

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return "unknown";
  return fmt("%.2f", a) + " " + fmt("%.2f", b) + " " + fmt("%.2f", c);
}

}  // namespace

bool same_step(double a, double b) { return std::abs(a - b) < 1e-9; }

Settings bench_settings() {
  Settings s;
  s.camera.orbit.elevation_deg = 20;
  s.scene.threshold = 32.0;
  s.engine.ert = 0.004f;
  s.engine.layout = std::nullopt;
  return s;
}

std::vector<Layout> bench_layouts(const Settings& s) {
  if (s.engine.layout) return {*s.engine.layout};
  return {Layout::plain, Layout::redundant};
}

double rmse(const ImageF& a, const ImageF& b) {
  TAUVIEW_CHECK(a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size());
  if (a.rgb.empty()) return 0;
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    double d = double(a.rgb[i]) - double(b.rgb[i]);
    sum += d * d;
  }
  return std::sqrt(sum / double(a.rgb.size()));
}

double psnr(double r) { return r > 0 ? 20.0 * std::log10(1.0 / r) : std::numeric_limits<double>::infinity(); }

std::string format_psnr(double p) { return std::isinf(p) ? "inf" : fmt("%.2f", p); }

double paper_fps(Method m, double step, char* letter) {
  struct P {
    Method m;
    double d;
    char l;
    double fps;
  };
  static const P kTable1[] = {{Method::standard, 0.45, 'a', 5.5},      {Method::standard, 0.9, 'b', 12.2},
                              {Method::preint, 0.45, 'c', 3.4},        {Method::preint, 0.9, 'd', 6.33},
                              {Method::preint_simple, 0.45, 'e', 3.95}, {Method::preint_simple, 0.9, 'f', 7.6}};
  for (auto& p : kTable1)
    if (p.m == m && same_step(p.d, step)) {
      if (letter) *letter = p.l;
      return p.fps;
    }
  if (letter) *letter = 0;
  return 0;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      auto c = line.find(':');
      if (c != std::string::npos) {
        std::string s = line.substr(c + 1);
        s.erase(0, s.find_first_not_of(" \t"));
        return s;
      }
    }
  return "unknown";
}

// [SECTION] Scene set-up (table1, large)

namespace {

struct SceneSetup {
  SceneResult info;
  std::shared_ptr<const PreparedVolume> volume;
  TransferFunction tf;
  std::vector<Camera> cameras;
  std::vector<Method> methods;
  std::vector<double> steps;
  bool sweep = false, extras = false;
};

// A generated 256^3 stand-in for the bonsai: smooth blobs and a shell, deterministic.
Volume make_large_fallback() {
  Volume v = sample_unit_cube(256, [](double px, double py, double pz) {
    double r = std::sqrt(px * px + py * py + pz * pz);
    double shell = std::exp(-std::pow((r - 0.7) / 0.03, 2));
    double blobs = std::exp(-((px - 0.3) * (px - 0.3) + py * py + pz * pz) / 0.05) +
                   0.8 * std::exp(-((px + 0.3) * (px + 0.3) + (py - 0.2) * (py - 0.2) + pz * pz) / 0.03);
    double wave = 0.15 * (1 + std::sin(12 * px) * std::sin(12 * py) * std::sin(12 * pz)) * (r < 0.7);
    return 0.6 * shell + 0.9 * blobs + wave;
  });
  v.name = "generated-256";
  return v;
}

}  // namespace

LargeRows large_scene_rows(bool shaded) {
  // d = 0.5 is the unlit target's row (>= 60 fps); shaded runs add the default method and the
  // Table 1 distances 0.45 and 0.9 (issue 11's shaded rows; each row's unlit twin gives the cost).
  if (!shaded) return {{Method::standard, Method::preint}, {0.5}};
  return {{Method::standard, Method::preint, Method::preint_full}, {0.45, 0.5, 0.9}};
}

namespace {

std::vector<Camera> orbit_cameras(const BenchConfig& c, int views, double radius) {
  std::vector<Camera> cams;
  const OrbitParams& o = c.settings.camera.orbit;
  for (int k = 0; k < views; ++k) {
    OrbitParams p = o;
    p.azimuth_deg = o.azimuth_deg + c.orbit_deg * k / views;
    cams.push_back(orbit_camera(p, radius));
  }
  return cams;
}

std::string camera_desc(const BenchConfig& c, int views) {
  const OrbitParams& o = c.settings.camera.orbit;
  std::string s = o.ortho ? "orthographic" : "perspective fov " + fmt("%g", o.fov_deg);
  s += ", zoom " + fmt("%g", o.zoom) + ", elevation " + fmt("%g", o.elevation_deg) + ", azimuth " +
       fmt("%g", o.azimuth_deg) + " + k*" + fmt("%g", c.orbit_deg / views) + " (" + std::to_string(views) +
       " views over " + fmt("%g", c.orbit_deg) + " deg)";
  return s;
}

SceneSetup setup_table1(const BenchConfig& c) {
  SceneSetup s;
  s.info.name = "table1";
  const Settings& set = c.settings;
  Volume v;
  if (!set.volume.empty()) {
    v = load_volume(set.volume, set.raw);
    s.info.volume_desc = set.volume;
  } else if (auto p = find_shared(c, "data/neghip_64x64x64_uint8.raw"); !p.empty()) {
    RawOptions r;
    r.dims = std::array<int64_t, 3>{64, 64, 64};
    v = read_raw(p, r);
    s.info.volume_desc = p;
  } else {
    v = make_builtin("marschner-lobb");
    s.info.volume_desc = "builtin:marschner-lobb";
    s.info.notes.push_back("neghip_64x64x64_uint8.raw not found (../shared/data): using builtin:marschner-lobb");
  }
  if (set.tf_path) {
    s.tf = load_tf(*set.tf_path);
    s.info.tf_desc = *set.tf_path;
  } else if (set.tf) {
    s.tf = *set.tf;
    s.info.tf_desc = "the session's TF";
  } else if (!set.volume.empty()) {
    // table1.json was designed for neghip; another volume gets its own default.
    s.tf = default_tf(v);
    s.info.tf_desc = "default TF of " + set.volume;
  } else if (auto p = find_shared(c, "tf/table1.json"); !p.empty()) {
    s.tf = load_tf(p);
    s.info.tf_desc = p;
  } else {
    s.tf = default_tf(v);
    s.info.tf_desc = "default TF of the volume";
    s.info.notes.push_back("tf/table1.json not found: using the volume's default TF");
  }
  auto size = c.size.value_or(std::array<int, 2>{256, 256});
  s.info.width = size[0], s.info.height = size[1];
  s.info.views = c.views;
  s.info.reference_views = c.views;
  s.info.reference_step = c.reference_step;
  double radius = v.bounding_radius();
  s.volume = std::make_shared<PreparedVolume>(std::move(v));
  s.cameras = orbit_cameras(c, c.views, radius);
  s.info.camera_desc = camera_desc(c, c.views);
  s.methods = c.methods;
  s.steps = c.steps;
  s.sweep = c.sweep;
  s.extras = c.extras;
  return s;
}

SceneSetup setup_large(const BenchConfig& c) {
  SceneSetup s;
  s.info.name = "large";
  Volume v;
  if (auto p = find_shared(c, "data/bonsai_256x256x256_uint8.raw.gz"); !p.empty()) {
    RawOptions r;
    r.dims = std::array<int64_t, 3>{256, 256, 256};
    v = read_raw(p, r);
    s.info.volume_desc = p;
  } else {
    v = make_large_fallback();
    s.info.volume_desc = "generated 256^3 (blobs and a shell)";
    s.info.notes.push_back("bonsai_256x256x256_uint8.raw.gz not found: using a generated 256^3 volume");
  }
  if (auto p = find_shared(c, "tf/bonsai.json"); !p.empty()) {
    s.tf = load_tf(p);
    s.info.tf_desc = p;
  } else {
    s.tf = default_tf(v);
    s.info.tf_desc = "default TF of the volume";
  }
  auto size = c.size.value_or(std::array<int, 2>{512, 512});
  s.info.width = size[0], s.info.height = size[1];
  // The ground truth of a 512^2 view through 256^3 takes seconds per view: fewer views, and a
  // reference over the first view only at a coarser sub-step.
  int views = std::max(1, std::min(c.views, 8));
  s.info.views = views;
  s.info.reference_views = 1;
  s.info.reference_step = c.large_reference_step;
  s.info.notes.push_back("large scene: " + std::to_string(views) + " views; RMSE against a reference of view 0 only, sub-step " +
                         fmt("%g", s.info.reference_step) + " grid units");
  double radius = v.bounding_radius();
  s.volume = std::make_shared<PreparedVolume>(std::move(v));
  s.cameras = orbit_cameras(c, views, radius);
  s.info.camera_desc = camera_desc(c, views);
  const LargeRows rows = large_scene_rows(c.settings.shading.on);
  s.methods = rows.methods, s.steps = rows.steps;
  return s;
}

// [SECTION] Timing: interleaved variants

struct Variant {
  Method method = Method::preint;
  double step = 1;
  bool ess = true;
  Layout layout = Layout::plain;
  Isa isa = Isa::scalar;
  int threads = 0;
  const Scene* scene = nullptr;
  std::vector<double> times;
  double samples = 0, nominal = 0;
  double sq_err = 0;
  size_t err_count = 0;
  bool keep_image = false;
  bool unlit = false;  // a shaded run's unlit twin of a row (timed only)
  ImageF image;
};

class Timer {
 public:
  Timer(const BenchConfig& c, Renderer& r, const SceneSetup& s, const std::vector<ImageF>& refs)
      : c_(c), r_(r), s_(s), refs_(refs) {}

  // The settings' options (ERT, lighting) with the variant's method, ESS, threads, ISA and layout.
  RenderOptions options(const Variant& v) const {
    RenderOptions o = render_options_for(c_.settings);
    o.method = v.method;
    o.width = s_.info.width, o.height = s_.info.height;
    o.ess = v.ess;
    o.threads = v.threads;
    o.isa = v.isa;
    o.layout = v.layout;
    o.reference_step = s_.info.reference_step;  // a `reference` row reproduces the cached ground truth
    if (v.unlit) o.shading.on = false;
    return o;
  }

  // Untimed warm-up pass that also measures samples and the error against the reference.
  void quality_pass(Variant& v) {
    RenderOptions o = options(v);
    const int views = int(s_.cameras.size());
    for (int k = 0; k < views; ++k) {
      RenderStats st = r_.render(*v.scene, s_.cameras[size_t(k)], o, frame_, nullptr);
      v.samples += double(st.samples) / views;
      v.nominal += st.nominal_samples / views;
      v.isa = st.isa;
      if (size_t(k) < refs_.size()) {
        ImageF img = composite(frame_, {0, 0, 0});
        const ImageF& ref = refs_[size_t(k)];
        for (size_t i = 0; i < img.rgb.size(); ++i) {
          double d = double(img.rgb[i]) - double(ref.rgb[i]);
          v.sq_err += d * d;
        }
        v.err_count += img.rgb.size();
        if (k == 0 && v.keep_image) v.image = std::move(img);
      }
    }
  }

  // Round-robin: each repetition renders every variant's orbit once, so that drifts of this
  // noisy machine spread over all variants instead of biasing whichever ran last.
  void time_all(std::vector<Variant>& vs, int reps) {
    for (int rep = 0; rep < reps; ++rep)
      for (auto& v : vs) {
        RenderOptions o = options(v);
        o.nominal = false;  // counted in quality_pass(); the timed frames render only
        for (auto& cam : s_.cameras) {
          auto t = Clock::now();
          r_.render(*v.scene, cam, o, frame_, nullptr);
          v.times.push_back(ms_since(t));
        }
      }
  }

 private:
  const BenchConfig& c_;
  Renderer& r_;
  const SceneSetup& s_;
  const std::vector<ImageF>& refs_;
  Frame frame_;
};

Variant make_variant(Method m, double d, bool ess, Layout l, Isa isa, int threads, const Scene* scene) {
  Variant v;
  v.method = m, v.step = d, v.ess = ess, v.layout = l, v.isa = isa, v.threads = threads, v.scene = scene;
  return v;
}

double variant_rmse(const Variant& v) { return v.err_count ? std::sqrt(v.sq_err / double(v.err_count)) : 0; }

template <class F>
double median_time_us(int n, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    auto t0 = Clock::now();
    f();
    t.push_back(ms_since(t0) * 1e3);
  }
  return median(t);
}

Isa resolve_isa(Isa requested) {
  if (requested == Isa::automatic) return best_isa();
  if (!isa_available(requested))
    throw Error(std::string("--isa ") + isa_name(requested) + ": this CPU or build has no " + isa_name(requested) +
                " kernel");
  return requested;
}

void bench_scene(const BenchConfig& c, Renderer& renderer, int threads, Isa isa, SceneSetup& s, SceneResult& out) {
  const Settings& set = c.settings;
  const std::vector<Layout> layouts = bench_layouts(set);
  out = s.info;
  out.threshold = set.scene.threshold, out.ert = set.engine.ert, out.table_size = set.scene.table_size;
  const PreparedVolume& pv = *s.volume;
  out.plain_bytes = pv.plain_bytes();
  if (std::find(layouts.begin(), layouts.end(), Layout::redundant) != layouts.end())
    out.redundant_bytes = pv.redundant_bytes();

  // Tables per (method, d, table size), baked once. preint-full's 2D table exists for 256 entries only.
  std::map<std::tuple<Method, double, int>, Scene> scenes;
  auto scene_for = [&](Method m, double d, int size = 0) -> const Scene& {
    if (!size) size = m == Method::preint_full ? 256 : set.scene.table_size;
    auto key = std::make_tuple(m, d, size);
    auto it = scenes.find(key);
    if (it == scenes.end()) {
      Settings q = set;  // the settings' threshold, window and lighting with this row's tables
      q.scene.method = m, q.scene.step = d, q.scene.table_size = size;
      it = scenes.emplace(key, make_scene(s.volume, s.tf, q)).first;
    }
    return it->second;
  };

  // Ground truth, once per view.
  logf(c, s.info.name + ": rendering the reference (" + std::to_string(out.reference_views) + " views, sub-step " +
              fmt("%g", out.reference_step) + ")");
  std::vector<ImageF> refs;
  {
    const Scene& rs = scene_for(Method::preint, s.steps.front());
    RenderOptions o;
    o.method = Method::reference;
    o.width = out.width, o.height = out.height;
    o.reference_step = out.reference_step;
    o.shading = set.shading;
    o.threads = threads;
    Frame f;
    for (int k = 0; k < out.reference_views; ++k) {
      renderer.render(rs, s.cameras[size_t(k)], o, f);
      refs.push_back(composite(f, {0, 0, 0}));
    }
    out.reference_image = refs.front();
  }
  Timer timer(c, renderer, s, refs);

  // The table's variants, then (table1) the one-thread variants of the speed ratios.
  std::vector<Variant> vs;
  for (Method m : s.methods)
    for (double d : s.steps)
      for (bool ess : {true, false})
        for (Layout l : layouts) {
          Variant v = make_variant(m, d, ess, l, isa, threads, &scene_for(m, d));
          v.keep_image = ess && l == layouts.front();
          vs.push_back(std::move(v));
        }
  const size_t n_table = vs.size();
  const double ratio_step = s.steps.back();
  const bool ratios = s.extras && std::find(s.methods.begin(), s.methods.end(), Method::preint) != s.methods.end();
  if (ratios) {
    const Scene* sc = &scene_for(Method::preint, ratio_step);
    vs.push_back(make_variant(Method::preint, ratio_step, false, Layout::plain, Isa::scalar, 1, sc));
    vs.push_back(make_variant(Method::preint, ratio_step, true, Layout::plain, Isa::scalar, 1, sc));
    for (Layout l : layouts) vs.push_back(make_variant(Method::preint, ratio_step, true, l, isa, 1, sc));
  }
  const size_t n_ratio_end = vs.size();
  if (ratios)
    for (Isa i : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512})
      if (isa_available(i)) vs.push_back(make_variant(Method::preint, ratio_step, true, Layout::plain, i, threads, &scene_for(Method::preint, ratio_step)));
  const size_t n_isa_end = vs.size();
  // A shaded run times the lit rows' unlit twins in the same passes: the cost of lighting.
  std::vector<size_t> unlit_of(n_table, SIZE_MAX);
  if (set.shading.on)
    for (size_t i = 0; i < n_table; ++i) {
      const Variant& v = vs[i];
      if (!v.ess || (v.method != Method::standard && v.method != Method::preint && v.method != Method::preint_full))
        continue;
      Variant u = make_variant(v.method, v.step, true, v.layout, isa, threads, v.scene);
      u.unlit = true;
      unlit_of[i] = vs.size();
      vs.push_back(std::move(u));
    }
  logf(c, s.info.name + ": " + std::to_string(vs.size()) + " variants x " + std::to_string(s.cameras.size()) +
              " views x " + std::to_string(c.reps) + " reps");
  for (auto& v : vs) timer.quality_pass(v);
  timer.time_all(vs, c.reps);

  for (size_t i = 0; i < n_table; ++i) {
    const Variant& v = vs[i];
    Row r;
    r.scene = s.info.name;
    r.method = v.method, r.step = v.step, r.ess = v.ess, r.layout = v.layout, r.isa = v.isa, r.threads = threads;
    r.paper_fps = s.info.name == "table1" ? paper_fps(v.method, v.step, &r.letter) : 0;
    r.median_ms = median(v.times);
    r.min_ms = *std::min_element(v.times.begin(), v.times.end());
    r.max_ms = *std::max_element(v.times.begin(), v.times.end());
    r.samples = v.samples, r.nominal = v.nominal;
    if (v.err_count) r.rmse = variant_rmse(v);
    if (unlit_of[i] != SIZE_MAX) r.unshaded_ms = median(vs[unlit_of[i]].times);
    out.rows.push_back(r);
    if (v.keep_image) out.images[{v.method, v.step}] = v.image;
  }

  // The faster layout for preint (ESS on) at the larger d picks the layout of the sweep.
  auto row_ms = [&](Method m, double d, bool ess, Layout l) {
    for (auto& r : out.rows)
      if (r.method == m && same_step(r.step, d) && r.ess == ess && r.layout == l) return r.median_ms;
    return 0.0;
  };
  Layout best_layout = layouts.front();
  for (Layout l : layouts)
    if (row_ms(Method::preint, ratio_step, true, l) < row_ms(Method::preint, ratio_step, true, best_layout))
      best_layout = l;

  if (ratios) {
    SpeedRatios sr;
    sr.step = ratio_step;
    sr.scalar_noess_ms = median(vs[n_table].times);
    sr.scalar_ess_ms = median(vs[n_table + 1].times);
    sr.best_ms = std::numeric_limits<double>::infinity();
    for (size_t i = n_ratio_end; i < n_isa_end; ++i) sr.per_isa_ms.push_back({vs[i].isa, median(vs[i].times)});
    for (size_t i = n_table + 2; i < n_ratio_end; ++i) {
      double m = median(vs[i].times);
      if (m < sr.best_ms) sr.best_ms = m, sr.best_layout = vs[i].layout, sr.best_isa = vs[i].isa;
    }
    sr.best_threads_ms = row_ms(Method::preint, ratio_step, true, sr.best_layout);
    out.ratios = sr;
  }

  if (s.extras) {
    TfChangeCost cost;
    // preint's unlit tables at the larger d (the summed, point and colour tables, no 2D table).
    auto params = [&](int size) {
      Settings q = set;
      q.scene.method = Method::preint, q.scene.step = ratio_step, q.scene.table_size = size, q.shading.on = false;
      return bake_params_for(q, pv.volume());
    };
    const BakeParams p = params(256);
    BakedTables t;
    cost.bake_us = median_time_us(101, [&] { t = bake_for(s.tf, p, pv.volume()); });
    EmptySpaceMap e;
    cost.classify_us = median_time_us(101, [&] { e = classify_macrocells(pv, t); });
    // The 2D table alone, from the summed integrals: what a TF edit adds for preint-full.
    auto full_ms = [&](int size, int reps) {
      std::vector<double> T = summed_integrals(s.tf, params(size));
      std::vector<Rgba> full;
      return median_time_us(reps, [&] { full = full_table(T.data(), size); }) / 1e3;
    };
    cost.full_ms = full_ms(256, 101);
    cost.full_1024_ms = full_ms(1024, 11);
    cost.full_4096_ms = full_ms(4096, 3);
    // Shaded preint-full's whole bake (both 2D tables, their interleaved copy, the moments), as
    // the viewer's edits: each on a thread of its own while the previous tables are alive,
    // those dropped after it.
    {
      Settings q = set;
      q.scene.method = Method::preint_full, q.scene.step = ratio_step, q.scene.table_size = 256;
      q.shading.on = true;
      const BakeParams lp = bake_params_for(q, pv.volume());
      auto prev = std::make_shared<const BakedTables>(bake_for(s.tf, lp, pv.volume()));
      std::vector<double> t_ms;
      for (int i = 0; i < 31; ++i) {
        std::shared_ptr<const BakedTables> next;
        std::thread([&] {
          const auto t0 = Clock::now();
          next = std::make_shared<const BakedTables>(bake_for(s.tf, lp, pv.volume()));
          t_ms.push_back(ms_since(t0));
        }).join();
        prev = next;
      }
      cost.lit_full_bake_ms = median(t_ms);
    }
    out.tf_cost = cost;
  }

  // The paper's L1 argument, measured: the same rows with a larger summed table.
  if (s.extras && !c.table_sizes.empty()) {
    std::vector<Variant> tv;
    std::vector<TableSizePoint> pts;
    for (Method m : {Method::standard, Method::preint})
      for (int size : c.table_sizes) {
        tv.push_back(make_variant(m, ratio_step, true, best_layout, isa, threads, &scene_for(m, ratio_step, size)));
        pts.push_back({m, size, size_t(size) * 16, 0, 0});
      }
    logf(c, s.info.name + ": table sizes, " + std::to_string(tv.size()) + " variants x " + std::to_string(c.reps) + " reps");
    for (auto& v : tv) timer.quality_pass(v);
    timer.time_all(tv, c.reps);
    for (size_t i = 0; i < tv.size(); ++i) {
      pts[i].median_ms = median(tv[i].times), pts[i].rmse = variant_rmse(tv[i]);
      out.table_sizes.push_back(pts[i]);
    }
  }

  if (s.sweep) {
    std::vector<Variant> sw;
    for (Method m : {Method::standard, Method::preint, Method::preint_simple, Method::preint_exact, Method::preint_full})
      for (double d : c.sweep_steps) {
        Variant v = make_variant(m, d, true, best_layout, isa, threads, &scene_for(m, d));
        sw.push_back(std::move(v));
      }
    int reps = std::max(1, c.reps / 2);
    logf(c, s.info.name + ": d sweep, " + std::to_string(sw.size()) + " variants x " + std::to_string(reps) + " reps");
    for (auto& v : sw) timer.quality_pass(v);
    timer.time_all(sw, reps);
    for (auto& v : sw) out.sweep.push_back({v.method, v.step, median(v.times), variant_rmse(v)});
  }

  // The claim, from the table rows (ESS on, faster layout) and the sweep.
  auto find_row = [&](Method m, double d) -> const Row* {
    for (auto& r : out.rows)
      if (r.method == m && same_step(r.step, d) && r.ess && r.layout == best_layout) return &r;
    return nullptr;
  };
  const Row* a = find_row(Method::standard, 0.45);
  const Row* b = find_row(Method::preint, 0.9);
  if (a && b && a->rmse && b->rmse) {
    Claim& cl = out.claim;
    cl.measured = true;
    cl.standard_rmse = *a->rmse, cl.preint_rmse = *b->rmse;
    cl.standard_ms = a->median_ms, cl.preint_ms = b->median_ms;
    cl.quality_holds = cl.preint_rmse <= cl.standard_rmse;
    cl.speed_holds = cl.standard_ms >= 2 * cl.preint_ms;
    // The sweep's own standard-at-0.45 point sets the bar (same views and pass as the others).
    double bar = cl.standard_rmse;
    for (auto& p : out.sweep)
      if (p.method == Method::standard && same_step(p.step, 0.45)) bar = p.rmse;
    for (auto& p : out.sweep)
      if (p.rmse <= bar && (!cl.fastest_found || p.median_ms < cl.fastest.median_ms)) cl.fastest = p, cl.fastest_found = true;
  }
}

}  // namespace

// [SECTION] run_bench

BenchResult run_bench(const BenchConfig& c) {
  if (c.scenes != "table1" && c.scenes != "large" && c.scenes != "all")
    throw Error("--scene: expected table1, large or all, got '" + c.scenes + "'");
  if (c.views < 1 || c.views > 360) throw Error("--views must be between 1 and 360");
  if (c.reps < 1 || c.reps > 1000) throw Error("--reps must be between 1 and 1000");
  const EngineSettings& e = c.settings.engine;
  BenchResult res;
  res.cpu = cpu_model();
  res.isa = resolve_isa(e.isa);
  res.load_before = load_average();
  res.shading = c.settings.shading;
  Renderer renderer(e.threads);
  res.threads = e.threads > 0 ? std::min(e.threads, renderer.max_threads()) : renderer.max_threads();
  std::vector<SceneSetup> setups;
  if (c.scenes != "large") setups.push_back(setup_table1(c));
  if (c.scenes != "table1") setups.push_back(setup_large(c));
  for (auto& s : setups) {
    for (auto& n : s.info.notes) logf(c, n);
    SceneResult r;
    bench_scene(c, renderer, res.threads, res.isa, s, r);
    if (c.settings.shading.on) r.gradient_bytes = s.volume->shaded_bytes(), r.gradient_ms = s.volume->shaded_build_ms();
    res.scenes.push_back(std::move(r));
  }
  res.load_after = load_average();
  return res;
}

}  // namespace tauview::bench
