// The interactive render loop that the viewer and `tauview bench --scene interactive` both
// drive (GL-free). The caller says what to show (ViewState: a shared Scene snapshot, a camera,
// the render options and the view's size) and reports input with timestamps (an interaction
// starts, continues, ends); the loop's own thread decides what to render next and publishes
// the newest displayable image of the whole view with what it is (DisplayFrame).
//
// What it renders:
// - While an interaction runs: governed frames (frame_governor.h). Each takes the newest
//   ViewState when it starts, at the governor's scale and sample distance; a new move does not
//   cancel the frame in flight (at 120 Hz input no frame would ever finish), the next frame
//   simply takes the newest state. A release (or set_view) does: the frame in flight shows an
//   older view, and refinement of the released one starts at once instead of a frame later.
// - When the interaction ends (an `end` event, or no move for kRestMs), and after a change made
//   without an interaction (set_view): progressive refinement (refinement.h). The first view
//   (no cost model yet): a stride-8 grid, then one render of the whole image. One render of the
//   full-quality image when the cost model says it fits a chunk; else a stride-4 grid, then the
//   full-resolution image in bands of rows, chunked by the cost model so that a new image can
//   appear at least every kRefineChunkMs, the missing pixels interpolated. The last image (pass
//   `final`) is bit-identical to one Renderer::render of the full image. A refinement image is
//   shown once it is at least as sharp as the interactive frame on screen (or kRefineChunkMs
//   after the release at the latest).
// - Any input (interact() with start or move, or set_view) cancels a refinement at its next
//   tile (CancelToken) and goes back to governed frames.
// - With the governor off (GovernorSettings::enabled = false) interactive frames are full
//   quality and a frame of the final view is final at once.
//
// Threads: every public member may be called from any one thread (the UI thread); the loop
// renders on its own thread with the renderer's worker pool (composing and converting images
// over a small pool of its own), and builds a new volume's redundant layout on threads of its
// own once the volume's first final image is out (frames render the plain layout until then). Published frames are shared and
// const; the loop reuses its frame buffers only after every reader has dropped them.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "frame_governor.h"
#include "frame_pool.h"
#include "render.h"

namespace tauview::ui {

// No move for this long counts as a release: the loop refines (a drag that rests).
inline constexpr double kRestMs = 150;
// Refinement shows a new image at least this often (its chunks are planned to fit).
inline constexpr double kRefineChunkMs = 50;

// What to show. The options' width and height are ignored: the full-quality image is
// view_w x view_h times `resolution` (at least 8 x 8).
struct ViewState {
  std::shared_ptr<const Scene> scene;
  // `scene`'s sample distance in multiples of the view's, base_step (a TF edit during a drag is
  // baked at the step the governed frames render: RenderLoop::step_factor_hint()). The loop
  // bakes the view's own step from it for full-quality images (scene_at_factor).
  double scene_factor = 1;
  double base_step = 0;  // the view's sample distance when scene_factor != 1
  Camera camera;
  RenderOptions options;
  int view_w = 0, view_h = 0;  // the view in framebuffer pixels
  float resolution = 1;        // the Rendering panel's resolution, in (0, 1]
  uint64_t tag = 0;            // the caller's id, returned with the frames that show it
};

enum class InputPhase { start, move, end };
enum class LayoutState { ready, deferred, building };
enum class Pass { interactive, refine, final };
const char* pass_name(Pass p);  // "interactive", "refine", "final"

struct DisplayFrame {
  // The whole view at frame->width x frame->height (the display stretches it to the view):
  // interactive frames are scale x the full-quality size, refinement frames are full size.
  std::shared_ptr<const Frame> frame;  // null until the first frame
  std::shared_ptr<const Frame8> frame8;  // the same image in 8 bits (to_rgba8), for the display
  Pass pass = Pass::final;
  double scale = 1;            // per axis, of the full-quality size (refine: 1)
  double step = 0;             // the sample distance rendered (world units)
  double step_factor = 1;      // ... in multiples of the scene's
  double exact_fraction = 1;   // refine: the share of pixels cast (the rest interpolated)
  double render_ms = 0;        // rendering this image: the frame, or the refinement so far
  double input_t_ms = -1;      // clock time of the newest input it reflects (-1: none)
  double publish_t_ms = 0;     // clock time it was published
  // Where the display interval goes (interactive frames; the interaction bench reports them):
  double start_t_ms = 0;       // clock time the loop took the view it shows
  double convert_ms = 0;       // making the 8-bit copy (to_rgba8)
  double overhead_ms = 0;      // the interval's part outside the render, as the governor saw it
  double predicted_ms = -1;    // the render time the governor's model predicted (-1: no model)
  uint64_t cancelled = 0;      // renders cancelled since the previous published frame
  double cancel_ms = -1;       // ... the last one's latency: input to the render stopping
  uint64_t serial = 0;         // counts published frames
  uint64_t tag = 0;            // ViewState::tag of the view it shows
  RenderStats stats;           // of the last render that went into it
  std::string error;           // set (and the last frame kept) when a render failed
};

// What the loop renders with: Renderer::render's signature. Tests give a fake (a blocking one
// makes a frame in flight deterministic); empty: the loop's own Renderer.
using RenderFn = std::function<RenderStats(const Scene&, const Camera&, const RenderOptions&, Frame&,
                                           const CancelToken*)>;

// The view's scene at `factor` x its sample distance: `v.scene` itself when it was baked there,
// else its tables baked again at that step with the same ESS map (it depends only on which values
// are visible) and, for a shaded scene, the same lighting. The step is base x factor, the product
// a bake at that factor from the view's own step computes, so the tables are the same bits.
std::shared_ptr<const Scene> scene_at_factor(const ViewState& v, double factor);

// The viewer's RenderLoop render_nice (see the constructor); the interaction bench's default.
inline constexpr int kViewerRenderNice = 10;

class RenderLoop {
 public:
  // on_publish runs on the loop's thread after each published frame (the viewer wakes its
  // event loop with it). render: see RenderFn. render_nice > 0: the loop's thread and every
  // thread it starts (the renderer's pool, the compose pool, the layout build) run at nice
  // +render_nice (lower_this_thread_priority), so the caller's thread, the viewer's UI thread,
  // takes a core at once for its edits and frames; 0: at the caller's priority.
  explicit RenderLoop(std::function<void()> on_publish = {}, RenderFn render = {}, int render_nice = 0);
  ~RenderLoop();
  RenderLoop(const RenderLoop&) = delete;
  RenderLoop& operator=(const RenderLoop&) = delete;

  // The loop's clock (ms since construction, steady): timestamps for interact().
  double now_ms() const;

  // A change without an interaction (a menu setting, a new volume, a resize): cancels a
  // refinement in flight and refines the new view (a governed interaction continues with it).
  void set_view(ViewState v);
  // Input at time t_ms (now_ms()) with the view it leads to. start/move: cancel refinement,
  // render governed frames; end: refine.
  void interact(InputPhase phase, ViewState v, double t_ms);
  void interact(InputPhase phase, ViewState v) { interact(phase, std::move(v), now_ms()); }

  // The sample-distance factor of the last governed frame while an interaction runs (1 else):
  // a TF edit during a drag bakes its scene at it (ViewState::scene_factor), so that neither
  // its own step's tables, which only the final image needs, nor the loop's re-bake at the
  // governed step are made per edit.
  double step_factor_hint() const { return step_factor_hint_.load(std::memory_order_relaxed); }

  void set_governor(const GovernorSettings& s);
  GovernorSettings governor() const;

  DisplayFrame latest() const;
  // True while the newest view's final image is not published yet (or an interaction runs).
  bool busy() const;
  // Blocks until the newest view's final image is published; false on timeout.
  bool wait_final(double timeout_s) const;
  uint64_t cancelled_count() const { return cancelled_.load(); }
  // The redundant voxel layout of the newest volume that asked for it: `deferred` until the
  // loop has published a final image of it (its first view renders the plain layout on every
  // core), then `building` (on threads of its own; frames still render the plain layout),
  // `ready` once built or when nothing asked for it.
  LayoutState layout_state() const { return layout_state_.load(); }
  // True until the redundant layout asked for is built (its frames render the plain one).
  bool preparing() const { return layout_state() != LayoutState::ready; }

 private:
  struct Worker;  // the loop thread's state (render_loop.cpp)
  void run();
  void publish(DisplayFrame f, bool final_for_view, uint64_t version);
  // A render stopped by its token: by_release, a governed frame (a release or set_view stops
  // it), else a refinement (any input does).
  void count_cancel(bool by_release = false);

  std::function<void()> on_publish_;
  RenderFn render_fn_;
  const int render_nice_;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::atomic<uint64_t> refine_gen_{0};  // bumped by input: cancels refinement
  std::atomic<double> step_factor_hint_{1};
  // Bumped by a release, set_view and shutdown: cancels a governed frame in flight (one at
  // full quality only at shutdown, stop_gen_: it may be the final image).
  std::atomic<uint64_t> release_gen_{0};
  std::atomic<uint64_t> stop_gen_{0};
  std::atomic<uint64_t> cancelled_{0};
  std::atomic<LayoutState> layout_state_{LayoutState::ready};
  mutable std::mutex mutex_;
  mutable std::condition_variable wake_, done_;
  // Under mutex_:
  ViewState view_;
  uint64_t view_version_ = 0;       // bumps with each set_view/interact
  uint64_t final_version_ = 0;      // the view version whose final image is published
  bool has_view_ = false, interacting_ = false, stop_ = false;
  double last_input_ms_ = -1;       // time of the newest input
  double last_bump_ms_ = -1;        // the first input since the loop took its view (cancel latency)
  double release_bump_ms_ = -1;     // ... the first release or set_view (a governed frame's cancel)
  double cancel_ms_ = -1;           // the latest cancel's latency, for the next frame
  GovernorSettings governor_settings_;
  bool governor_dirty_ = false;
  DisplayFrame published_;
  uint64_t cancelled_since_publish_ = 0;
  std::thread thread_;  // last: starts after every member above exists
};

}  // namespace tauview::ui
