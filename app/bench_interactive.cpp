// [SECTION] Volumes and scenes
// [SECTION] Recording the loop's frames
// [SECTION] Figures from the frames
// [SECTION] Scenarios: orbit, tf-drag, interrupt
// [SECTION] Output: JSON and text
#include "bench_interactive.h"

#include "bench.h"

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

#include "error.h"
#include "render_loop.h"
#include "scene_builder.h"
#include "session.h"

namespace tauview::bench {

using ui::DisplayFrame;
using ui::InputPhase;
using ui::Pass;
using ui::RenderLoop;
using ui::ViewState;

namespace {

// This thread's CPU time and scheduling counters (Linux: RUSAGE_THREAD), for the TF drag's edits.
struct ThreadUsage {
  double cpu_ms = 0;
  long involuntary = 0, voluntary = 0, faults = 0;
};
ThreadUsage thread_usage() {
  ThreadUsage u;
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  u.cpu_ms = double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) / 1e6;
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) == 0) u.involuntary = ru.ru_nivcsw, u.voluntary = ru.ru_nvcsw, u.faults = ru.ru_minflt;
  return u;
}

void logf(const InteractiveConfig& c, const std::string& s) {
  if (c.log) std::fprintf(c.log, "bench interactive: %s\n", s.c_str());
}

// [SECTION] Volumes and scenes

std::string find_file(const InteractiveConfig& c, const std::string& rel) { return find_shared_file(c.shared_dir, rel); }

// An N^3 uint8 volume with structure at every scale (a shell, two blobs, a wave inside), like
// the large bench scene's fallback; the sine factors are separable, computed once per axis.
Volume generated(int n) {
  Volume v;
  v.dims = {n, n, n};
  v.data8.resize(v.voxel_count());
  std::vector<double> p(static_cast<size_t>(n)), s(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) p[size_t(i)] = 2.0 * i / (n - 1) - 1, s[size_t(i)] = std::sin(12 * p[size_t(i)]);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double px = p[size_t(x)], py = p[size_t(y)], pz = p[size_t(z)];
        const double r2 = px * px + py * py + pz * pz, r = std::sqrt(r2);
        const double d = (r - 0.7) / 0.03;
        const double shell = d * d < 50 ? std::exp(-d * d) : 0.0;
        const double b1 = r2 - 0.6 * px + 0.09, b2 = r2 + 0.6 * px - 0.4 * py + 0.13;
        const double blobs = (b1 < 1.5 ? std::exp(-b1 / 0.05) : 0.0) + (b2 < 1.0 ? 0.8 * std::exp(-b2 / 0.03) : 0.0);
        const double wave = r < 0.7 ? 0.15 * (1 + s[size_t(x)] * s[size_t(y)] * s[size_t(z)]) : 0.0;
        v.data8[v.index(x, y, z)] = uint8_t(std::lround(std::clamp(0.6 * shell + 0.9 * blobs + wave, 0.0, 1.0) * 255));
      }
  v.name = "generated-" + std::to_string(n);
  return v;
}

std::vector<InteractiveVolume> default_volumes(const InteractiveConfig& c) {
  std::vector<InteractiveVolume> out;
  const std::string bonsai = find_file(c, "data/bonsai_256x256x256_uint8.raw.gz");
  const std::string bonsai_tf = find_file(c, "tf/bonsai.json");
  const std::string head = find_file(c, "data/ct_head_256x256x113_uint16.raw.gz");
  if (bonsai.empty()) {
    logf(c, "skipping bonsai: ../shared/data/bonsai_256x256x256_uint8.raw.gz not found");
  } else {
    RawOptions raw;
    raw.dims = std::array<int64_t, 3>{256, 256, 256};
    out.push_back({"bonsai", bonsai, raw, std::nullopt, std::nullopt});
    if (bonsai_tf.empty()) logf(c, "skipping bonsai with its TF: ../shared/tf/bonsai.json not found");
    else out.push_back({"bonsai", bonsai, raw, bonsai_tf, 32.0});  // the large bench scene's threshold
  }
  if (head.empty()) {
    logf(c, "skipping ct_head: ../shared/data/ct_head_256x256x113_uint16.raw.gz not found");
  } else {
    RawOptions raw;
    raw.dims = std::array<int64_t, 3>{256, 256, 113};
    raw.type = SampleType::u16;
    out.push_back({"ct_head", head, raw, std::nullopt, std::nullopt});
  }
  out.push_back({"generated-512", "generated:512", {}, std::nullopt, std::nullopt});
  return out;
}

struct Prepared {
  std::shared_ptr<const PreparedVolume> volume;
  TransferFunction tf;
  ui::SceneParams params;
  std::string tf_desc;
  Layout layout = Layout::plain;
  double radius = 1;
};

Prepared prepare(const InteractiveConfig& c, const InteractiveVolume& iv) {
  Prepared p;
  Volume v;
  if (iv.path.rfind("generated:", 0) == 0) v = generated(std::stoi(iv.path.substr(10)));
  else v = load_volume(iv.path, iv.raw);
  p.tf = iv.tf ? load_tf(*iv.tf) : default_tf(v);
  p.tf_desc = iv.tf ? std::filesystem::path(*iv.tf).filename().string() : "default";
  if (iv.threshold) p.tf_desc += " threshold " + std::to_string(int(std::lround(*iv.threshold)));
  p.radius = v.bounding_radius();
  auto pv = std::make_shared<PreparedVolume>(std::move(v));
  if (c.layout) {
    p.layout = *c.layout;
  } else {
    // The faster layout where it needs under a quarter of the memory.
    const double ram = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
    p.layout = double(pv->redundant_bytes()) < 0.25 * ram ? Layout::redundant : Layout::plain;
  }
  p.volume = std::move(pv);
  p.params.step = c.step;
  // Once, as the viewer's loader does (its editor passes its window with every edit): without
  // it each build_scene scanned a 16-bit volume for its value range (default_window), 12 ms of
  // ct_head's 15 ms CPU time per edit, outside the table time reported.
  p.params.window = default_window(p.volume->volume());
  p.params.threshold = iv.threshold;
  p.params.shade = c.shading.on;
  return p;
}

ViewState make_view(const InteractiveConfig& c, const Prepared& p, std::shared_ptr<const Scene> scene,
                    double azimuth, uint64_t tag) {
  ViewState v;
  v.scene = std::move(scene);
  OrbitParams o;
  o.azimuth_deg = azimuth, o.elevation_deg = 20;
  v.camera = orbit_camera(o, p.radius);
  v.options.threads = c.threads;
  v.options.isa = c.isa;
  v.options.layout = p.layout;
  // As the viewer sends it (ViewerController::make_view): the scene's method, no nominal count.
  v.options.method = p.params.method;
  v.options.nominal = false;
  v.options.shading = c.shading;
  v.view_w = c.size[0], v.view_h = c.size[1];
  v.tag = tag;
  return v;
}

// [SECTION] Recording the loop's frames

struct Recorder {
  std::mutex mutex;
  std::vector<DisplayFrame> frames;
  std::atomic<RenderLoop*> loop{nullptr};
  void on_publish() {
    RenderLoop* l = loop.load();
    if (!l) return;
    DisplayFrame f = l->latest();
    std::lock_guard<std::mutex> lock(mutex);
    frames.push_back(std::move(f));
  }
  std::vector<DisplayFrame> take() {
    std::lock_guard<std::mutex> lock(mutex);
    return std::move(frames);
  }
};

// Sends events at hz from now for `seconds`, the view of event k from make(k, n); returns the
// views by tag (tag = k + 1) and the release time. keep_scenes false: each view but the last
// drops its scene once the loop has it (analyse gets them back from its scene_of), as the viewer
// drops an edit's scene: the bench holding all of a TF drag's scenes kept every edit's tables
// alive, so each bake wrote into fresh pages (about 1040 page faults per lit edit on bonsai,
// 2.4 ms of the edit's 5.3 ms CPU time) where the viewer's reuses the last ones (TableStore).
template <class Make>
double drive(RenderLoop& loop, double seconds, double hz, Make make, std::vector<ViewState>& views,
             bool keep_scenes = true) {
  const int n = std::max(1, int(std::lround(seconds * hz)));
  const double t0 = loop.now_ms();
  for (int k = 0; k <= n; ++k) {
    const double target = t0 + 1000.0 * k / hz;
    const double wait = target - loop.now_ms();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(wait));
    ViewState v = make(k, n);
    v.tag = views.size() + 1;
    views.push_back(v);
    loop.interact(k == 0 ? InputPhase::start : InputPhase::move, v, loop.now_ms());
    if (!keep_scenes && views.size() >= 2) views[views.size() - 2].scene.reset();
  }
  const double release = loop.now_ms();
  loop.interact(InputPhase::end, views.back(), release);
  return release;
}

// [SECTION] Figures from the frames

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const size_t i = size_t(std::max(0.0, std::ceil(p / 100.0 * double(v.size())) - 1));
  return v[std::min(i, v.size() - 1)];
}

// PSNR of RGB (premultiplied, over black) of a shown frame stretched to the reference's size
// (bilinear, pixel centres, as the display's linear filter does); +inf when identical.
double psnr_of(const Frame& shown, const Frame& ref) {
  double sum = 0;
  const int W = ref.width, H = ref.height;
  for (int y = 0; y < H; ++y) {
    const double sy = std::clamp((y + 0.5) * shown.height / H - 0.5, 0.0, double(shown.height - 1));
    const int y0 = int(sy), y1 = std::min(y0 + 1, shown.height - 1);
    const double fy = sy - y0;
    for (int x = 0; x < W; ++x) {
      const double sx = std::clamp((x + 0.5) * shown.width / W - 0.5, 0.0, double(shown.width - 1));
      const int x0 = int(sx), x1 = std::min(x0 + 1, shown.width - 1);
      const double fx = sx - x0;
      const float *a = shown.pixel(x0, y0), *b = shown.pixel(x1, y0), *cc = shown.pixel(x0, y1), *d = shown.pixel(x1, y1);
      const float* r = ref.pixel(x, y);
      for (int k = 0; k < 3; ++k) {
        const double top = a[k] + fx * (b[k] - a[k]), bottom = cc[k] + fx * (d[k] - cc[k]);
        const double e = top + fy * (bottom - top) - r[k];
        sum += e * e;
      }
    }
  }
  const double mse = sum / (3.0 * W * H);
  return mse > 0 ? 10 * std::log10(1.0 / mse) : INFINITY;
}

Frame full_render(Renderer& r, const ViewState& v) {
  RenderOptions o = v.options;
  o.width = v.view_w, o.height = v.view_h;
  Frame f;
  r.render(*scene_at_factor(v, 1), v.camera, o, f);  // the view's own step (a drag's edit may not be)
  return f;
}

// A view's scene again (its own step) by its index, for the views drive() dropped it from.
using SceneOf = std::function<std::shared_ptr<const Scene>(size_t)>;

// views[i], its scene rebuilt by scene_of where drive() dropped it.
ViewState view_at(const std::vector<ViewState>& views, size_t i, const SceneOf& scene_of) {
  ViewState v = views[i];
  if (!v.scene && scene_of) v.scene = scene_of(i), v.scene_factor = 1, v.base_step = 0;
  return v;
}

// The figures of one scenario: frames shown between `begin` and `release` (the interaction),
// and after it the refinement to the final image.
void analyse(const InteractiveConfig& c, Renderer& renderer, const std::vector<DisplayFrame>& frames,
             const std::vector<ViewState>& views, double begin, double release, InteractiveResult& out,
             const SceneOf& scene_of = {}) {
  std::vector<double> times, scales, latencies, render, convert, overhead, mispredict, step_ratio;
  std::vector<const DisplayFrame*> shown;
  double last = -1;
  for (const DisplayFrame& f : frames) {
    if (f.pass != Pass::interactive || f.publish_t_ms < begin || f.publish_t_ms > release || !f.frame) continue;
    if (last >= 0) times.push_back(f.publish_t_ms - last);
    last = f.publish_t_ms;
    render.push_back(f.render_ms), convert.push_back(f.convert_ms), overhead.push_back(f.overhead_ms);
    if (f.predicted_ms >= 0) mispredict.push_back(f.render_ms - f.predicted_ms);
    if (f.predicted_ms > 0 && f.step_factor > 1) step_ratio.push_back(f.render_ms / f.predicted_ms);
    scales.push_back(f.scale);
    out.step_max = std::max(out.step_max, f.step_factor);
    if (f.input_t_ms >= 0) latencies.push_back(f.publish_t_ms - f.input_t_ms);
    shown.push_back(&f);
  }
  out.frames = int(shown.size());
  if (!times.empty()) {
    out.frame_ms_p50 = percentile(times, 50), out.frame_ms_p95 = percentile(times, 95);
    out.frame_ms_p99 = percentile(times, 99), out.fps_median = 1000.0 / *out.frame_ms_p50;
  }
  if (!render.empty()) {
    out.render_ms_p50 = percentile(render, 50), out.convert_ms_p50 = percentile(convert, 50);
    out.overhead_ms_p50 = percentile(overhead, 50);
  }
  if (!mispredict.empty()) out.misprediction_ms_p50 = percentile(mispredict, 50);
  out.step_frames = int(step_ratio.size());
  if (!step_ratio.empty()) out.step_ratio_p50 = percentile(step_ratio, 50);
  if (!scales.empty()) out.scale_min = *std::min_element(scales.begin(), scales.end()), out.scale_median = percentile(scales, 50);
  if (!latencies.empty()) out.latency_ms_p50 = percentile(latencies, 50), out.latency_ms_p95 = percentile(latencies, 95);
  const DisplayFrame* final_frame = nullptr;
  for (const DisplayFrame& f : frames) {
    if (f.publish_t_ms < release || f.pass == Pass::interactive) continue;
    if (!out.first_refined_ms) out.first_refined_ms = f.publish_t_ms - release;
    if (f.pass == Pass::refine) shown.push_back(&f);
    if (f.pass == Pass::final) final_frame = &f;
  }
  if (final_frame) out.full_quality_ms = final_frame->publish_t_ms - release;
  // Quality: every shown refinement image and up to psnr_frames governed frames, evenly spread.
  std::vector<double> psnr;
  const size_t governed = size_t(out.frames), pick = size_t(std::max(2, c.psnr_frames));
  std::vector<const DisplayFrame*> compared;
  // (each comparison costs a full render: the governed frames sampled, the refinement images
  // all when few, else the first two and the last)
  if (governed <= pick) {
    compared.assign(shown.begin(), shown.begin() + std::ptrdiff_t(governed));
  } else {
    for (size_t j = 0; j < pick; ++j) compared.push_back(shown[j * (governed - 1) / (pick - 1)]);
  }
  const size_t refined = shown.size() - governed;
  for (size_t j = 0; j < refined; ++j)
    if (refined <= 3 || j < 2 || j + 1 == refined) compared.push_back(shown[governed + j]);
  for (const DisplayFrame* fp : compared) {
    const DisplayFrame& f = *fp;
    if (f.tag == 0 || f.tag > views.size()) continue;
    psnr.push_back(psnr_of(*f.frame, full_render(renderer, view_at(views, f.tag - 1, scene_of))));
  }
  if (!psnr.empty()) {
    const double m = percentile(psnr, 50);
    if (std::isfinite(m)) out.psnr_median = m;
    else out.psnr_median = 99.0;  // identical: reported as 99 dB
  }
  if (final_frame && final_frame->tag >= 1 && final_frame->tag <= views.size()) {
    const ViewState v = view_at(views, final_frame->tag - 1, scene_of);
    Frame ref = full_render(renderer, v);
    // One full frame: the median of three renders into the reused frame, as the viewer's pooled
    // frames are (a single render into a new frame also timed its zero-fill and page faults).
    RenderOptions o = v.options;
    o.width = v.view_w, o.height = v.view_h;
    std::vector<double> full;
    const std::shared_ptr<const Scene> own = scene_at_factor(v, 1);
    for (int rep = 0; rep < 3; ++rep) {
      const auto t = std::chrono::steady_clock::now();
      renderer.render(*own, v.camera, o, ref);
      full.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
    }
    out.full_ms = percentile(full, 50);
    out.final_frame = final_frame->frame;
    out.final_identical = final_frame->frame->width == ref.width && final_frame->frame->height == ref.height &&
                          std::memcmp(final_frame->frame->rgba.data(), ref.rgba.data(), ref.rgba.size() * sizeof(float)) == 0;
  }
}

// [SECTION] Scenarios

// The TF with one control point dragged by phase u in [0, 1] (one back-and-forth): the middle
// opacity point moves along the data axis by up to 8% of the window between its neighbours, or,
// for a two-point TF, the upper point's opacity swings by half.
TransferFunction dragged(const TransferFunction& tf, double u) {
  TransferFunction t = tf;
  const double wave = std::sin(2 * std::numbers::pi * u);
  auto& op = t.opacity;
  if (op.size() >= 3) {
    const size_t i = op.size() / 2;
    const double span = op.back().s - op.front().s;
    const double lo = op[i - 1].s + 1e-3 * span, hi = op[i + 1].s - 1e-3 * span;
    op[i].s = std::clamp(op[i].s + 0.08 * span * wave, lo, hi);
  } else {
    op.back().a = std::clamp(op.back().a * (1 + 0.5 * wave), 0.0, 0.999);
  }
  return t;
}

// Shows v and waits for its final image; returns the time from set_view to that image and the
// images shown.
std::pair<double, int> begin_scenario(RenderLoop& loop, Recorder& rec, const ViewState& v) {
  const double t0 = loop.now_ms();
  loop.set_view(v);
  loop.wait_final(120);
  const std::vector<DisplayFrame> frames = rec.take();
  return {frames.empty() ? -1.0 : frames.back().publish_t_ms - t0, int(frames.size())};
}

}  // namespace

std::vector<InteractiveResult> run_interactive_bench(const InteractiveConfig& c) {
  std::vector<InteractiveResult> results;
  const std::vector<InteractiveVolume> volumes = c.volumes.empty() ? default_volumes(c) : c.volumes;
  for (const InteractiveVolume& iv : volumes) {
    logf(c, "loading " + iv.name + " (" + iv.path + ")");
    const Prepared p = prepare(c, iv);
    const ui::BuiltScene base = ui::build_scene(p.volume, p.tf, p.params);
    Recorder rec;
    RenderLoop loop([&] { rec.on_publish(); }, {}, c.render_nice);
    rec.loop = &loop;
    ui::GovernorSettings gs;
    gs.target_fps = c.target_fps;
    loop.set_governor(gs);
    Renderer renderer(c.threads);
    auto result = [&](const char* scenario) {
      InteractiveResult r;
      r.scenario = scenario, r.volume = iv.name, r.tf = p.tf_desc, r.layout = layout_name(p.layout), r.size = c.size;
      r.shading = c.shading;
      return r;
    };
    {  // orbit: 180 degrees in 2 s, events at 120 Hz, then release
      std::vector<ViewState> views;
      // The volume opened (the model taught by its first view).
      const double opened = loop.now_ms();
      const auto [first_ms, first_images] = begin_scenario(loop, rec, make_view(c, p, base.scene, 0, 0));
      // The orbit measures the volume ready: its redundant layout built (the loop builds it on
      // threads of its own once the first view's final image is out; the plain one renders until then).
      for (int i = 0; i < 240000 && loop.preparing(); ++i) std::this_thread::sleep_for(std::chrono::microseconds(500));
      const double layout_ms = loop.now_ms() - opened;
      const double begin = loop.now_ms();
      const double release = drive(loop, c.orbit_s, c.event_hz, [&](int k, int n) {
        return make_view(c, p, base.scene, c.orbit_deg * k / n, 0);
      }, views);
      loop.wait_final(120);
      InteractiveResult r = result("orbit");
      analyse(c, renderer, rec.take(), views, begin, release, r);
      if (first_ms >= 0) r.first_view_ms = first_ms, r.first_view_images = first_images, r.layout_ms = layout_ms;
      results.push_back(r);
      logf(c, format_interactive_text({r}));
    }
    {  // tf-drag: a control point dragged for 2 s; each edit (60 Hz) rebuilds the tables
      std::vector<ViewState> views;
      std::vector<double> table_ms, table_cpu_ms;
      double involuntary = 0, voluntary = 0, faults = 0;
      begin_scenario(loop, rec, make_view(c, p, base.scene, 30, 0));
      const double begin = loop.now_ms();
      // As the viewer: its UI thread takes the editor's newest TF and rebuilds the scene once
      // per UI frame, at most 60 a second (viewer_app.cpp), so the pointer's 120 Hz moves reach
      // the loop as 60 Hz edits (rebuilding per move would do twice the viewer's table work, on
      // the two cores the frames render on).
      const double edit_hz = std::min(c.event_hz, 60.0);
      const double release = drive(loop, c.drag_s, edit_hz, [&](int k, int n) {
        // At the governed frames' step, as the viewer bakes an edit while the point is held.
        const ThreadUsage u0 = thread_usage();
        const ui::BuiltScene b = ui::build_scene(p.volume, dragged(p.tf, double(k) / n), p.params, loop.step_factor_hint());
        const ThreadUsage u1 = thread_usage();
        table_ms.push_back((b.bake_us + b.ess_us) / 1000);
        table_cpu_ms.push_back(u1.cpu_ms - u0.cpu_ms);
        involuntary += double(u1.involuntary - u0.involuntary), voluntary += double(u1.voluntary - u0.voluntary);
        faults += double(u1.faults - u0.faults);
        ViewState v = make_view(c, p, b.scene, 30, 0);
        v.scene_factor = b.step_factor, v.base_step = b.base_step;
        return v;
      }, views, false);
      loop.wait_final(120);
      InteractiveResult r = result("tf-drag");
      const int n_edits = int(views.size()) - 1;
      analyse(c, renderer, rec.take(), views, begin, release, r, [&](size_t i) {
        return ui::build_scene(p.volume, dragged(p.tf, double(i) / std::max(1, n_edits)), p.params).scene;
      });
      if (!table_ms.empty()) {
        r.table_ms_p50 = percentile(table_ms, 50), r.table_ms_p95 = percentile(table_ms, 95);
        const double n = double(table_ms.size());
        r.table_cpu_ms_p50 = percentile(table_cpu_ms, 50);
        r.table_involuntary = involuntary / n, r.table_voluntary = voluntary / n, r.table_faults = faults / n;
      }
      results.push_back(r);
      logf(c, format_interactive_text({r}));
    }
    {  // interrupt: a refinement in flight, then a drag
      std::vector<ViewState> views;
      begin_scenario(loop, rec, make_view(c, p, base.scene, 60, 0));
      ViewState still = make_view(c, p, base.scene, 75, 0);
      still.tag = 1;
      views.push_back(still);
      const double set_t = loop.now_ms();
      loop.set_view(still);
      // Wait for the first refinement image, or 10 ms into the refinement: a view whose full
      // image fits one refinement chunk is one render, with no image before the final one.
      for (int i = 0; i < 20000 && loop.now_ms() - set_t < 10; ++i) {
        const DisplayFrame f = loop.latest();
        if (f.tag == 1) break;
        std::this_thread::sleep_for(std::chrono::microseconds(250));
      }
      const DisplayFrame shown = loop.latest();
      const bool in_flight = !(shown.tag == 1 && shown.pass == Pass::final);
      const double begin = loop.now_ms();
      const double release = drive(loop, c.interrupt_s, c.event_hz, [&](int k, int n) {
        return make_view(c, p, base.scene, 75 + 10.0 * k / n, 0);
      }, views);
      loop.wait_final(120);
      const std::vector<DisplayFrame> frames = rec.take();
      InteractiveResult r = result("interrupt");
      analyse(c, renderer, frames, views, begin, release, r);
      // The refinement's cancel travels with the next frame published, at the latest the drag's
      // first governed frame (a refinement image being composed when the input came may be
      // published before it). A later cancel is a release cancelling a governed frame: not what
      // this figure measures (it once reported ~17 ms, a frame's length then: issue 10 (c)).
      for (const DisplayFrame& f : frames) {
        if (f.publish_t_ms < begin) continue;
        if (f.cancel_ms >= 0 && f.cancelled > 0) {
          r.cancel_ms = f.cancel_ms;
          break;
        }
        if (f.pass == Pass::interactive) break;
      }
      if (!in_flight) logf(c, iv.name + ": the refinement ended before the drag: no cancel to measure");
      results.push_back(r);
      logf(c, format_interactive_text({r}));
    }
    logf(c, iv.name + " (" + p.tf_desc + ", " + layout_name(p.layout) + ") done");
  }
  return results;
}

// [SECTION] Output

Json interactive_json(const std::vector<InteractiveResult>& rs) {
  Json arr = Json::array();
  auto num = [](const std::optional<double>& v) { return v ? Json::number(*v) : Json(); };
  for (const InteractiveResult& r : rs) {
    Json o = Json::object();
    o.set("scenario", Json::string(r.scenario));
    o.set("volume", Json::string(r.volume));
    o.set("tf", Json::string(r.tf));
    Json size = Json::array();
    size.push(Json::number(r.size[0]));
    size.push(Json::number(r.size[1]));
    o.set("size", std::move(size));
    o.set("fps_median", num(r.fps_median));
    o.set("frame_ms_p50", num(r.frame_ms_p50));
    o.set("frame_ms_p95", num(r.frame_ms_p95));
    o.set("frame_ms_p99", num(r.frame_ms_p99));
    o.set("scale_min", num(r.scale_min));
    o.set("scale_median", num(r.scale_median));
    o.set("latency_ms_p50", num(r.latency_ms_p50));
    o.set("latency_ms_p95", num(r.latency_ms_p95));
    o.set("first_refined_ms", num(r.first_refined_ms));
    o.set("full_quality_ms", num(r.full_quality_ms));
    o.set("final_identical", r.final_identical ? Json::boolean(*r.final_identical) : Json());
    o.set("psnr_median", num(r.psnr_median));
    o.set("cancel_ms", num(r.cancel_ms));
    o.set("table_ms_p50", num(r.table_ms_p50));
    o.set("table_ms_p95", num(r.table_ms_p95));
    // The lighting as the table1 bench's rows give it: the session's "shading" object, flat, with
    // "on" and "segments" named "shade" and "segment_lighting".
    const Json lighting = shading_to_json(r.shading);
    for (const auto& [key, value] : lighting.members())
      o.set(key == "on" ? "shade" : key == "segments" ? "segment_lighting" : key, value);
    arr.push(std::move(o));
  }
  return arr;
}

std::string format_interactive_text(const std::vector<InteractiveResult>& rs) {
  std::ostringstream o;
  auto f = [](const std::optional<double>& v, const char* fmt = "%.1f") {
    if (!v) return std::string("-");
    char b[32];
    std::snprintf(b, sizeof b, fmt, *v);
    return std::string(b);
  };
  o << "interactive (the viewer's render loop, no window)\n";
  o << "| volume | TF | scenario | fps | frame ms p50/p95/p99 | scale min/med | latency ms p50/p95 | first refined ms | "
       "full quality ms | identical | PSNR dB | cancel ms | one full frame ms | step max |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  // A lit row says so in its TF cell (the lighting itself is printed once, below).
  auto tf_cell = [](const InteractiveResult& r) { return r.shading.on ? r.tf + ", lit" : r.tf; };
  for (const InteractiveResult& r : rs) {
    o << "| " << r.volume << " (" << r.layout << ") | " << tf_cell(r) << " | " << r.scenario << " | " << f(r.fps_median)
      << " | " << f(r.frame_ms_p50) << "/" << f(r.frame_ms_p95) << "/" << f(r.frame_ms_p99) << " | "
      << f(r.scale_min, "%.2f") << "/" << f(r.scale_median, "%.2f") << " | " << f(r.latency_ms_p50) << "/"
      << f(r.latency_ms_p95) << " | " << f(r.first_refined_ms) << " | " << f(r.full_quality_ms) << " | "
      << (r.final_identical ? (*r.final_identical ? "yes" : "NO") : "-") << " | " << f(r.psnr_median) << " | "
      << f(r.cancel_ms) << " | " << f(r.full_ms) << " | " << f(r.step_max, "%.2f") << " |\n";
  }
  o << "\nwhere the governed frames' display interval goes (medians, ms)\n";
  o << "| volume | TF | scenario | interval | render | outside the render | of it the 8-bit copy | render minus predicted | "
       "frames at a larger step: n, render / predicted |\n";
  o << "|---|---|---|---|---|---|---|---|---|\n";
  for (const InteractiveResult& r : rs)
    o << "| " << r.volume << " | " << tf_cell(r) << " | " << r.scenario << " | " << f(r.frame_ms_p50) << " | "
      << f(r.render_ms_p50) << " | " << f(r.overhead_ms_p50) << " | " << f(r.convert_ms_p50) << " | "
      << f(r.misprediction_ms_p50) << " | " << r.step_frames << ", " << f(r.step_ratio_p50, "%.2f") << " |\n";
  for (const InteractiveResult& r : rs)
    if (r.table_ms_p50)
      o << "tf-drag of " << r.volume << " (" << tf_cell(r) << "): each edit's table bake and ESS classification "
        << f(r.table_ms_p50, "%.2f") << " ms median, " << f(r.table_ms_p95, "%.2f") << " ms p95; its CPU time "
        << f(r.table_cpu_ms_p50, "%.2f") << " ms median; per edit " << f(r.table_involuntary, "%.2f")
        << " involuntary and " << f(r.table_voluntary, "%.2f") << " voluntary context switches, "
        << f(r.table_faults, "%.1f") << " minor faults\n";
  if (!rs.empty() && rs[0].shading.on) {
    const Shading& sh = rs[0].shading;
    char b[160];
    std::snprintf(b, sizeof b, "lit: ambient %g, diffuse %g, specular %g, power %g, light ", sh.ambient, sh.diffuse,
                  sh.specular, sh.specular_power);
    o << b << light_name(sh) << ", segments " << segment_lighting_name(sh.segments) << ", gradient opacity "
      << gradient_opacity_name(sh) << "\n";
  }
  for (const InteractiveResult& r : rs)
    if (r.first_view_ms)
      o << "first view of " << r.volume << " (" << r.tf << "): final image " << f(r.first_view_ms) << " ms after opening, "
        << r.first_view_images << " image(s) shown; ready (layout built) after " << f(r.layout_ms) << " ms\n";
  o << "size " << (rs.empty() ? 0 : rs[0].size[0]) << "x" << (rs.empty() ? 0 : rs[0].size[1])
    << "; fps and frame times are display intervals of the governed frames during the interaction\n";
  return o.str();
}

}  // namespace tauview::bench
