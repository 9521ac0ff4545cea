// `tauview bench --scene interactive`: the viewer's own render loop (ui/render_loop.h:
// governor, refinement, render thread) driven without a window over scripted interactions, as
// the viewer drives it: a 2 s orbit of 180 degrees with input at 120 Hz then release, a 2 s TF
// control-point drag (each edit rebuilds the scene's tables, at the viewer's UI rate of 60 Hz,
// as the editor does), and a drag
// that interrupts a refinement. Measured, never asserted (docs/viewer.md has the table).
#pragma once

#include <array>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "io/volume_io.h"
#include "json.h"
#include "render.h"

namespace tauview::bench {

struct InteractiveVolume {
  std::string name;                 // shown in the report
  std::string path;                 // a file, builtin:NAME, or "generated:N" (N^3 uint8)
  RawOptions raw;
  std::optional<std::string> tf;    // a TF file; none = the volume's default TF
  std::optional<double> threshold;  // data value
};

struct InteractiveConfig {
  std::vector<InteractiveVolume> volumes;  // empty: the four (absent files skipped)
  std::array<int, 2> size{875, 756};
  int threads = 0;
  Isa isa = Isa::automatic;
  std::optional<Layout> layout;  // none: redundant where it needs under a quarter of RAM
  double target_fps = 30;
  double orbit_s = 2, orbit_deg = 180, drag_s = 2, interrupt_s = 0.5, event_hz = 120;
  double step = 0.5;             // the viewer's default sample distance
  // Lighting (--shade and the lighting options, as render takes them): every scenario lit, as
  // the viewer renders a lit view; the tables then carry the lit ones (the moment table and, for
  // preint-full, the back-weighted 2D table), so each TF-drag event rebakes those too.
  Shading shading;
  int psnr_frames = 4;           // governed frames per scenario compared with a full render
  std::optional<std::string> shared_dir;
  std::FILE* log = stderr;
  // The loop's threads (the renderer's pool, its own) at nice +render_nice, as the viewer runs
  // them (RenderLoopOptions); 0: at the driving thread's priority (--render-nice).
  int render_nice = 0;
};

// One scenario on one volume; a figure that does not apply is empty (JSON null).
struct InteractiveResult {
  std::string scenario;  // orbit | tf-drag | interrupt
  std::string volume, tf, layout;
  Shading shading;       // the config's (on = lit)
  std::array<int, 2> size{0, 0};
  std::optional<double> fps_median, frame_ms_p50, frame_ms_p95, frame_ms_p99;
  std::optional<double> scale_min, scale_median, latency_ms_p50, latency_ms_p95;
  std::optional<double> first_refined_ms, full_quality_ms;
  std::optional<bool> final_identical;
  std::optional<double> psnr_median, cancel_ms;
  // tf-drag only: each event's scene rebuild (table bake + ESS classification, on the driving
  // thread as the viewer's UI thread does it), ms.
  std::optional<double> table_ms_p50, table_ms_p95;
  // ... the same edits' CPU time on that thread (CLOCK_THREAD_CPUTIME_ID, median, ms) and, per
  // edit (means, RUSAGE_THREAD), the times another thread took its core (involuntary context
  // switches), it slept (voluntary: a lock, the allocator) and its minor page faults: where the
  // wall time beyond the CPU time goes (text output only).
  std::optional<double> table_cpu_ms_p50, table_involuntary, table_voluntary, table_faults;
  // Where the governed frames' display interval goes (medians, ms; text output only): the
  // render, the 8-bit copy, and everything outside the render as the governor saw it.
  std::optional<double> render_ms_p50, convert_ms_p50, overhead_ms_p50;
  std::optional<double> misprediction_ms_p50;  // render minus the governor's prediction
  // Frames at a larger sample distance (the floor): how many, and their render / prediction
  // (median): whether the model's step-free share fits this volume.
  int step_frames = 0;
  std::optional<double> step_ratio_p50;
  // orbit only: the volume's first view (a fresh loop, no cost model): set_view to its final
  // image, and the images shown on the way (text output only).
  std::optional<double> first_view_ms;
  int first_view_images = 0;
  std::optional<double> layout_ms;  // ... and to its redundant layout built (the orbit starts then)
  int frames = 0;       // interactive frames shown
  double step_max = 1;  // the largest sample-distance factor the governor used
  double full_ms = 0;   // one full render of the final view, by the loop's renderer, for scale
  std::shared_ptr<const Frame> final_frame;  // the final image shown (tests compare it)
};

// Throws Error for unusable input (an explicit volume that cannot be read).
std::vector<InteractiveResult> run_interactive_bench(const InteractiveConfig& c);

Json interactive_json(const std::vector<InteractiveResult>& r);
std::string format_interactive_text(const std::vector<InteractiveResult>& r);

}  // namespace tauview::bench
