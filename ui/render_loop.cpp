// [SECTION] Public calls (any one caller thread)
// [SECTION] The loop's thread: choosing the next render
// [SECTION] Governed interactive frames
// [SECTION] Progressive refinement
#include "render_loop.h"

#include <algorithm>
#include <cmath>

#include "error.h"
#include "refinement.h"

namespace tauview::ui {

const char* pass_name(Pass p) {
  switch (p) {
    case Pass::interactive: return "interactive";
    case Pass::refine: return "refine";
    case Pass::final: return "final";
  }
  return "?";
}

namespace {

void full_size(const ViewState& v, int& w, int& h) {
  const double r = std::clamp(double(v.resolution), 0.01, 1.0);
  w = std::max(8, int(std::lround(v.view_w * r)));
  h = std::max(8, int(std::lround(v.view_h * r)));
}

bool same_camera(const Camera& a, const Camera& b) {
  for (int i = 0; i < 3; ++i)
    if (a.position[i] != b.position[i] || a.forward[i] != b.forward[i] || a.right[i] != b.right[i] ||
        a.up[i] != b.up[i])
      return false;
  return a.ortho == b.ortho && a.half_extent == b.half_extent;
}

// Whether two views give the same full-quality image.
bool same_image(const ViewState& a, const ViewState& b) {
  int aw, ah, bw, bh;
  full_size(a, aw, ah);
  full_size(b, bw, bh);
  const RenderOptions &x = a.options, &y = b.options;
  return a.scene == b.scene && a.scene_factor == b.scene_factor && a.base_step == b.base_step &&
         same_camera(a.camera, b.camera) && aw == bw && ah == bh && x.method == y.method &&
         x.ert == y.ert && x.ess == y.ess && x.threshold_skip == y.threshold_skip && x.threads == y.threads &&
         x.isa == y.isa && x.layout == y.layout && x.reference_step == y.reference_step &&
         // the lighting is an option, not part of the scene (a slider changes only it)
         x.shading == y.shading && x.gradient_budget == y.gradient_budget;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::shared_ptr<const Scene> scene_at_factor(const ViewState& v, double factor) {
  factor = std::max(factor, 1.0);
  if (!v.scene || factor == v.scene_factor) return v.scene;
  // The tables of a longer segment (pre-integration folds d into them: the opacity correction).
  BakeParams p = v.scene->bake;
  const double base = v.scene_factor == 1 ? p.step : v.base_step;
  p.step = factor == 1 ? base : base * factor;
  return std::make_shared<Scene>(bake_scene(v.scene->volume, v.scene->tf, p, v.scene->ess));
}

// [SECTION] Public calls

RenderLoop::RenderLoop(std::function<void()> on_publish, RenderFn render, int render_nice)
    : on_publish_(std::move(on_publish)),
      render_fn_(std::move(render)),
      render_nice_(render_nice),
      thread_([this] { run(); }) {}

RenderLoop::~RenderLoop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    refine_gen_.fetch_add(1);
    release_gen_.fetch_add(1);
    stop_gen_.fetch_add(1);
  }
  wake_.notify_all();
  thread_.join();
}

double RenderLoop::now_ms() const { return ms_since(t0_); }

void RenderLoop::set_view(ViewState v) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    view_ = std::move(v);
    has_view_ = true;
    ++view_version_;
    refine_gen_.fetch_add(1);  // under the lock: the loop reads it with the version it matches
    release_gen_.fetch_add(1);
    const double now = now_ms();
    if (last_bump_ms_ < 0) last_bump_ms_ = now;
    if (release_bump_ms_ < 0) release_bump_ms_ = now;
  }
  wake_.notify_all();
}

void RenderLoop::interact(InputPhase phase, ViewState v, double t_ms) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    view_ = std::move(v);
    has_view_ = true;
    ++view_version_;
    last_input_ms_ = t_ms;
    interacting_ = phase != InputPhase::end;
    refine_gen_.fetch_add(1);
    if (phase == InputPhase::end) release_gen_.fetch_add(1);
    const double now = now_ms();
    if (last_bump_ms_ < 0) last_bump_ms_ = now;
    if (phase == InputPhase::end && release_bump_ms_ < 0) release_bump_ms_ = now;
  }
  wake_.notify_all();
}

void RenderLoop::set_governor(const GovernorSettings& s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    governor_settings_ = s;
    governor_dirty_ = true;
  }
  wake_.notify_all();
}

GovernorSettings RenderLoop::governor() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return governor_settings_;
}

DisplayFrame RenderLoop::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

bool RenderLoop::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return has_view_ && (interacting_ || final_version_ != view_version_);
}

bool RenderLoop::wait_final(double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return done_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
    return stop_ || !has_view_ || (!interacting_ && final_version_ == view_version_);
  });
}

void RenderLoop::publish(DisplayFrame f, bool final_for_view, uint64_t version) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f.publish_t_ms = now_ms();
    f.cancelled = cancelled_since_publish_;
    f.cancel_ms = cancel_ms_;
    cancelled_since_publish_ = 0;
    cancel_ms_ = -1;
    f.serial = published_.serial + 1;
    if (!f.frame) f.frame = published_.frame, f.frame8 = published_.frame8;  // an error keeps the last image
    published_ = std::move(f);
    if (final_for_view) final_version_ = version;
  }
  if (on_publish_) on_publish_();
  done_.notify_all();
}

void RenderLoop::count_cancel(bool by_release) {
  cancelled_.fetch_add(1);
  std::lock_guard<std::mutex> lock(mutex_);
  ++cancelled_since_publish_;
  const double from = by_release ? release_bump_ms_ : last_bump_ms_;
  cancel_ms_ = from >= 0 ? now_ms() - from : -1;
}

// [SECTION] The loop's thread

struct RenderLoop::Worker {
  explicit Worker(RenderLoop& l) : loop(l) {}
  RenderLoop& loop;
  std::unique_ptr<Renderer> renderer;
  int renderer_threads = -1;
  FramePool pool;
  Frame8Pool pool8;
  // Composing the shown refinement image and the 8-bit copies, split by rows over the cores
  // (2-4 ms per 875x756 image on one thread; the renderer's workers sleep meanwhile).
  ThreadPool cpu;
  static constexpr double kPoolMinPixels = 1 << 18;
  FrameGovernor governor;
  CostModel lattice_cost;         // base-grid chunks (their rays are spread out: a cost of their own)
  CostModel band_cost;            // full-resolution bands, in RefineImage::row_work() units
  bool governor_interacting = false;
  bool governor_taught = false;      // the first refinement's chunks taught the governor
  uint64_t interactive_version = 0;  // the view version of the last interactive frame
  ViewState interactive_view;        // ... and its view
  std::shared_ptr<const Frame> interactive_frame;
  bool interactive_full = false;     // ... rendered at full quality
  double shown_scale = 1;            // the scale of the image on screen
  bool shown_interactive = false;
  // The display interval's clock: since when the loop has worked without waiting for input (the
  // last interactive frame's publish, or the end of a wait; -1 after anything else), and the
  // time it took the current view.
  double busy_since = -1, start_t = 0;
  Frame scratch;                     // refinement chunks (compact frames), reused
  // The scene at a larger sample distance (governed frames at the scale floor), cached.
  std::shared_ptr<const Scene> coarse_source, coarse;
  double coarse_factor = 0;

  // The redundant voxel layout is built on first use, on one thread, inside the first render
  // that asks for it: the first view of a volume took 4-5x one render (1.1-1.5 s under load,
  // bench "first view"). The loop builds it on threads of its own instead and renders the plain
  // layout until it is there (the layouts hold the same samples: the same bits). The build
  // starts only once a final image of the volume is out: built beside the first view it took
  // both cores from it (a 512^3's first image 252-274 -> 324-341 ms), and the cores are idle
  // after the final image anyway.
  std::thread layout_thread;
  std::shared_ptr<const PreparedVolume> layout_pending;   // wanted, waiting for a final image
  std::shared_ptr<const PreparedVolume> layout_building;  // being built (or built)
  std::atomic<bool> layout_done{false};

  ~Worker() {
    if (layout_thread.joinable()) layout_thread.join();
  }

  // The layout to render `want` with now.
  Layout layout_for(const Scene& s, Layout want) {
    if (want != Layout::redundant || !s.volume) return want;
    if (layout_building == s.volume)
      return layout_done.load(std::memory_order_acquire) ? Layout::redundant : Layout::plain;
    if (layout_pending != s.volume) {
      layout_pending = s.volume;
      loop.layout_state_ = LayoutState::deferred;
    }
    return Layout::plain;
  }

  // After a final image: builds the layout the frames asked for (on its own threads).
  void start_layout_build() {
    if (!layout_pending) return;
    if (layout_thread.joinable()) layout_thread.join();  // the last volume's (rare: a new volume mid-build)
    layout_building = std::move(layout_pending);
    layout_pending = nullptr;
    layout_done = false;
    loop.layout_state_ = LayoutState::building;
    layout_thread = std::thread([this, v = layout_building] {
      if (v->volume().is16) v->redundant16();
      else v->redundant8();
      layout_done.store(true, std::memory_order_release);
      // (Unless another volume asked meanwhile: it stays deferred.)
      LayoutState building = LayoutState::building;
      loop.layout_state_.compare_exchange_strong(building, LayoutState::ready);
    });
  }

  RenderStats render(const Scene& s, const Camera& c, const RenderOptions& opts, Frame& out, const CancelToken* cancel) {
    RenderOptions o = opts;
    o.layout = layout_for(s, opts.layout);
    if (loop.render_fn_) return loop.render_fn_(s, c, o, out, cancel);
    if (!renderer || renderer_threads != opts.threads) {
      renderer = std::make_unique<Renderer>(opts.threads);
      renderer_threads = opts.threads;
    }
    return renderer->render(s, c, o, out, cancel);
  }

  // scene_at_factor, cached: the governed frames of one view at one factor bake once.
  std::shared_ptr<const Scene> scene_at(const ViewState& v, double factor) {
    factor = std::max(factor, 1.0);
    if (factor == v.scene_factor) return v.scene;
    if (coarse && coarse_source == v.scene && coarse_factor == factor) return coarse;
    auto c = scene_at_factor(v, factor);
    coarse_source = v.scene, coarse = c, coarse_factor = factor;
    return c;
  }

  void interactive(const ViewState& v, uint64_t version, double input_t, uint64_t release_gen);
  // Publishes with the frame's 8-bit copy (the display uploads that).
  // Returns the clock time just before publishing.
  double send(DisplayFrame f, bool final_for_view, uint64_t version) {
    if (f.frame) {
      const auto t = std::chrono::steady_clock::now();
      std::shared_ptr<Frame8> f8 = pool8.acquire(f.frame->width, f.frame->height);
      // (A small frame on this thread alone: under load the pool's second thread may be
      // descheduled, and its join then costs more than the copy; measured 2.6 ms for a 263x227
      // copy at load 9.)
      to_rgba8(*f.frame, *f8, double(f.frame->width) * f.frame->height >= kPoolMinPixels ? &cpu : nullptr);
      f.frame8 = std::move(f8);
      f.convert_ms = ms_since(t);
    }
    f.start_t_ms = start_t;
    const double now = loop.now_ms();
    if (f.pass == Pass::interactive && f.error.empty()) {
      // What the interval had besides the render (the bench's "frame ms" is the interval).
      f.overhead_ms = std::max(0.0, now - (busy_since >= 0 ? busy_since : start_t) - f.render_ms);
      governor.report_overhead(f.overhead_ms);
    }
    loop.publish(std::move(f), final_for_view, version);
    if (final_for_view) start_layout_build();
    return now;
  }
  void refine(const ViewState& v, uint64_t version, uint64_t gen, double input_t);
};

void RenderLoop::run() {
  // Before the Worker: its pools' threads (and the Renderer's, made on first use) inherit it.
  lower_this_thread_priority(render_nice_);
  Worker w(*this);
  for (;;) {
    ViewState v;
    uint64_t version = 0, gen = 0, release_gen = 0;
    bool interacting = false;
    double input_t = -1;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      for (;;) {
        if (stop_) return;
        if (governor_dirty_) {
          w.governor.set_settings(governor_settings_);
          governor_dirty_ = false;
        }
        if (!has_view_) {
          wake_.wait(lock);
          w.busy_since = now_ms();
          continue;
        }
        if (interacting_) {
          if (view_version_ != w.interactive_version) break;  // a new state to show
          const double idle = now_ms() - last_input_ms_;
          if (idle >= kRestMs) {  // the pointer rests: as a release
            interacting_ = false;
            continue;
          }
          wake_.wait_for(lock, std::chrono::duration<double, std::milli>(kRestMs - idle));
          w.busy_since = now_ms();
          continue;
        }
        if (final_version_ != view_version_) break;
        wake_.wait(lock);
        w.busy_since = now_ms();
      }
      v = view_;
      version = view_version_;
      gen = refine_gen_.load();
      release_gen = release_gen_.load();
      // The next input's time and the next release's: what a cancel of this render waits from
      // (a governed frame is cancelled by a release, not by the moves before it).
      last_bump_ms_ = release_bump_ms_ = -1;
      interacting = interacting_;
      input_t = last_input_ms_;
    }
    w.start_t = now_ms();
    if (interacting) {
      w.interactive(v, version, input_t, release_gen);
    } else {
      if (w.governor_interacting) {
        w.governor.end_interaction();
        w.governor_interacting = false;
      }
      step_factor_hint_.store(1, std::memory_order_relaxed);
      w.busy_since = -1;  // a refinement is no part of a display interval of governed frames
      w.refine(v, version, gen, input_t);
    }
  }
}

// [SECTION] Governed interactive frames

void RenderLoop::Worker::interactive(const ViewState& v, uint64_t version, double input_t, uint64_t release_gen) {
  int fw, fh;
  full_size(v, fw, fh);
  if (!governor_interacting) {
    governor.begin_interaction(fw, fh);
    governor_interacting = true;
  }
  const GovernorChoice choice = governor.next(fw, fh);
  int w, h;
  FrameGovernor::scaled_size(fw, fh, choice.scale, w, h);
  interactive_version = version;
  DisplayFrame out;
  out.pass = Pass::interactive;
  out.scale = choice.scale;
  out.step_factor = choice.step_factor;
  out.input_t_ms = input_t;
  out.tag = v.tag;
  if (governor.model().ready()) out.predicted_ms = governor.model().predict(frame_work(double(w) * h, choice.step_factor));
  try {
    if (!v.scene) throw Error("no scene to render");
    loop.step_factor_hint_.store(std::max(choice.step_factor, 1.0), std::memory_order_relaxed);
    const std::shared_ptr<const Scene> scene = scene_at(v, choice.step_factor);
    RenderOptions o = v.options;
    o.width = w, o.height = h;
    o.lattice_stride = 1, o.lattice_x = o.lattice_y = 0;
    std::shared_ptr<Frame> frame = pool.acquire(w, h);
    // Moves do not cancel a governed frame (at 120 Hz input none would finish); a release or a
    // change without an interaction does: refinement of the view then starts at once.
    // A frame at full quality is not cancelled by a release: it is the final image when the
    // view is the released one (the governor off, or a view that fits the budget).
    const bool full = w == fw && h == fh && choice.step_factor <= 1;
    const CancelToken cancel = full ? CancelToken{&loop.stop_gen_, 0} : CancelToken{&loop.release_gen_, release_gen};
    const auto t = std::chrono::steady_clock::now();
    out.stats = render(*scene, v.camera, o, *frame, &cancel);
    out.render_ms = ms_since(t);
    if (out.stats.cancelled) {
      busy_since = -1;
      return loop.count_cancel(true);
    }
    governor.report(double(w) * h, choice.step_factor, out.render_ms);
    governor_taught = true;
    out.step = scene->tables->step;
    out.frame = frame;
    interactive_frame = frame;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  interactive_view = v;
  interactive_full = out.error.empty() && w == fw && h == fh && choice.step_factor <= 1;
  shown_scale = choice.scale, shown_interactive = true;
  busy_since = send(std::move(out), false, version);
}

// [SECTION] Progressive refinement

void RenderLoop::Worker::refine(const ViewState& v, uint64_t version, uint64_t gen, double input_t) {
  int fw, fh;
  full_size(v, fw, fh);
  DisplayFrame out;
  out.tag = v.tag;
  out.input_t_ms = input_t;
  // The governed frame on screen is already the full-quality image of this view: it is final.
  if (interactive_full && interactive_frame && same_image(v, interactive_view)) {
    out.frame = interactive_frame;
    out.step = scene_at(v, 1)->tables->step;
    out.stats.isa = Isa::scalar;
    send(std::move(out), true, version);
    shown_interactive = false, shown_scale = 1;
    return;
  }
  try {
    if (!v.scene) throw Error("no scene to render");
    const std::shared_ptr<const Scene> own = scene_at(v, 1);  // the view's own step
    const Scene& scene = *own;
    out.step = scene.tables->step;
    // Chunks leave room in the 50 ms for composing the shown image; one render of the whole
    // image needs none, and takes the 50 ms. Whether it fits: the governed frames' model (at
    // step factor 1 its work is pixels).
    const double chunk_ms = 0.7 * kRefineChunkMs;
    // The first view (no cost model yet): a coarse grid, then one render of the whole image
    // (plan_refinement), not re-planned into bands by the grid's time.
    const bool first_view = !governor.model().ready();
    std::vector<LatticeChunk> plan = plan_refinement(fw, fh, lattice_cost, governor.model(), chunk_ms, kRefineChunkMs);
    // The bands' model, in row_work() units, once the base grid is known (below).
    CostModel bands;
    const CancelToken cancel{&loop.refine_gen_, gen};
    const auto t_start = std::chrono::steady_clock::now();
    RenderOptions o = v.options;
    o.width = fw, o.height = fh;
    if (plan.size() == 1 && plan[0].stride == 1 && plan[0].row0 == 0 && plan[0].rows == 0) {
      // One render of the whole image, straight into the frame to publish.
      o.lattice_stride = 1, o.lattice_x = o.lattice_y = 0, o.lattice_row0 = o.lattice_rows = 0;
      std::shared_ptr<Frame> frame = pool.acquire(fw, fh);
      out.stats = render(scene, v.camera, o, *frame, &cancel);
      const double ms = ms_since(t_start);
      if (out.stats.cancelled) return loop.count_cancel();
      if (!governor_taught) governor.report(double(fw) * fh, 1, ms);
      out.render_ms = ms;
      out.pass = Pass::final;
      out.frame = std::move(frame);
    }
    RefineImage image;
    if (!out.frame) image.reset(fw, fh, pool.acquire(fw, fh));
    std::vector<double> row_work;  // per row, from the base grid
    const auto band_work = [&](const LatticeChunk& c) {
      if (row_work.empty()) return double(c.width(fw)) * c.height(fh);
      double w = 0;
      for (int k = 0; k < c.height(fh); ++k) w += row_work[size_t(c.row0 + k)];
      return w;
    };
    double last_shown = 0;
    int shown_stride = 0;
    for (size_t i = 0; i < plan.size() && !out.frame; ++i) {
      const LatticeChunk c = plan[i];  // a copy: the plan is replanned below
      o.lattice_stride = c.stride, o.lattice_x = c.x, o.lattice_y = c.y;
      o.lattice_row0 = c.row0, o.lattice_rows = c.rows;
      const auto t = std::chrono::steady_clock::now();
      out.stats = render(scene, v.camera, o, scratch, &cancel);
      const double ms = ms_since(t);
      if (out.stats.cancelled) return loop.count_cancel();
      const double px = double(scratch.width) * scratch.height;
      const double work = c.stride == 1 ? band_work(c) : px;
      if (c.stride == 1) {
        band_cost.add(work, ms), bands = band_cost;
        // The remaining bands, sized by what this one cost.
        if (!row_work.empty() && i + 1 < plan.size()) {
          const std::vector<LatticeChunk> b = plan_bands(row_work, c.row0 + c.height(fh), bands, chunk_ms);
          plan.resize(i + 1);
          plan.insert(plan.end(), b.begin(), b.end());
        }
      } else {
        lattice_cost.add(px, ms);
      }
      // Until governed frames have taught the governor, the full-resolution chunks do (its
      // first interaction then starts near the budget). Not a grid's: its scattered rays cost
      // 3-5x a coherent frame's per pixel.
      if (!governor_taught && c.stride == 1) governor.report(px, 1, ms);
      image.add(c, scratch);
      if (c.stride > 1 && i == 0 && image.complete_stride() > 0) {
        // The base grid shows where the rays will cost (the object) and where ESS makes them
        // almost free: plan the bands by it.
        // (The first view keeps its plan: the whole image next.)
        row_work = image.row_work();
        if (!first_view) {
          if (!band_cost.ready()) {
            // No band measured yet: the governed frames' per-pixel model, spread over the work.
            double total = 0;
            for (double rw : row_work) total += rw;
            const double full_ms = governor.model().predict(double(fw) * fh);
            if (governor.model().ready() && total > 0)
              bands.add(total, full_ms), bands.add(total / 4, governor.model().predict(double(fw) * fh / 4));
          } else {
            bands = band_cost;
          }
          const std::vector<LatticeChunk> b = plan_bands(row_work, 0, bands, chunk_ms);
          plan.resize(1);
          plan.insert(plan.end(), b.begin(), b.end());
        }
      }
      const double now = ms_since(t_start);
      out.render_ms = now;
      if (image.complete()) {
        out.pass = Pass::final;
        out.frame = image.release();
        break;
      }
      const int stride = image.complete_stride();
      if (stride == 0) continue;
      // Shown once at least as sharp as the governed frame on screen (or a chunk after the
      // release at the latest), then whenever waiting for the next chunk would leave the
      // image older than a chunk's time, or a finer grid completes.
      const bool sharp = !shown_interactive || 1.0 / stride >= shown_scale - 1e-9 || now >= kRefineChunkMs;
      double next_ms = 0;
      if (i + 1 < plan.size()) {
        const LatticeChunk& n = plan[i + 1];
        const double npx = double(n.width(fw)) * n.height(fh);
        next_ms = n.stride == 1 ? bands.predict(band_work(n)) : lattice_cost.predict(npx);
      }
      const bool due = now + next_ms - last_shown > kRefineChunkMs || (shown_stride && stride < shown_stride) ||
                       shown_stride == 0;
      if (!sharp || !due) continue;
      // Input that came during the chunk: composing (and converting) an image of a view being
      // left would only delay the cancel.
      if (cancel.cancelled()) return loop.count_cancel();
      std::shared_ptr<Frame> shown = pool.acquire(fw, fh);
      image.compose(*shown, &cpu, &cancel);
      // Input during the compose: the image (unfinished) is dropped, not converted and shown
      // (under load composing took 3-6 ms, which a cancel waited for: issue 10 (c)).
      if (cancel.cancelled()) return loop.count_cancel();
      DisplayFrame f = out;
      f.pass = Pass::refine;
      f.frame = std::move(shown);
      f.exact_fraction = image.exact_fraction();
      f.render_ms = ms_since(t_start);
      send(std::move(f), false, version);
      shown_interactive = false, shown_scale = 1.0 / stride;
      last_shown = ms_since(t_start), shown_stride = stride;
    }
  } catch (const std::exception& e) {
    out.error = e.what();
    out.frame = nullptr;
  }
  governor_taught = true;
  out.pass = Pass::final;
  out.exact_fraction = 1;
  shown_interactive = false, shown_scale = 1;
  send(std::move(out), true, version);
}

}  // namespace tauview::ui
