// The renderer's entry point: a frame snapshot (volume, baked tables, ESS map, camera, options)
// in, a float RGBA image out. Workers only read the snapshot (no shared mutable state); the
// caller builds the next one.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera.h"
#include "lighting.h"
#include "prepared_volume.h"
#include "tables.h"
#include "thread_pool.h"
#include "transfer_function.h"

namespace tauview {

enum class Isa { scalar, sse4, avx2, avx512, automatic };
const char* isa_name(Isa i);
Isa parse_isa(const std::string& name);  // throws Error
// Whether this build has a kernel for the ISA and this CPU can run it.
bool isa_available(Isa i);
// The best available ISA (what `automatic` resolves to).
Isa best_isa();

struct Scene {
  std::shared_ptr<const PreparedVolume> volume;
  std::shared_ptr<const BakedTables> tables;
  std::shared_ptr<const EmptySpaceMap> ess;  // null: no empty-space skipping
  // The continuous TF, read by `reference` (which does not use the tables) and threshold.
  TransferFunction tf;
  std::optional<double> threshold;
  // What `tables` were baked from (bake_scene): a copy at another sample distance changes only
  // bake.step.
  BakeParams bake;
};

// The tables a method needs, derived in this one place: preint-full gets its 2D table, shading
// (shade) the first-moment table and, for preint-full, the back-weighted 2D table.
BakeParams bake_params(Method method, double step, std::optional<double> threshold, DataWindow window,
                       int table_size = 256, bool shade = false);

// How long bake_scene's two steps took (the viewer shows them).
struct SceneBuildTimes {
  double bake_us = 0;  // bake_for: summed, point, colour-tau (and the 2D tables, the moments)
  double ess_us = 0;   // classify_macrocells (0 when `ess` was passed in)
};

// The one bake + classify: every scene (render, bench, viewer, the render loop's coarse step)
// is built here. Bakes `p`'s tables for the volume and classifies its macrocells against them,
// unless `ess` is given: the ESS map depends only on which values are visible, not on the
// sample distance, so a copy of a scene at another step reuses its map. Throws Error for
// parameters bake() rejects.
Scene bake_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf, const BakeParams& p,
                 std::shared_ptr<const EmptySpaceMap> ess = nullptr, SceneBuildTimes* times = nullptr);

// bake_scene(bake_params(...)), with the volume's default window when none is given.
Scene make_scene(std::shared_ptr<const PreparedVolume> volume, const TransferFunction& tf,
                 Method method, double step, std::optional<double> threshold,
                 std::optional<DataWindow> window = std::nullopt, int table_size = 256, bool shade = false);

struct RenderOptions {
  Method method = Method::preint;
  int width = 256, height = 256;
  float ert = 0.004f;           // early ray termination when translucency < ert (0 = off)
  bool ess = true;              // empty-space skipping (needs scene.ess)
  bool threshold_skip = true;   // the paper's s_max rule (tests turn it off to prove it exact)
  int threads = 0;              // 0 = all
  Isa isa = Isa::automatic;
  Layout layout = Layout::plain;
  double reference_step = 1.0 / 32;  // `reference`: sub-step in grid units
  // Count stats.nominal_samples (0 when off). It needs every ray's box intersection, which
  // packets that ESS clears as a whole need for nothing else: off, they are not set up at all.
  bool nominal = true;
  // Pixel lattice: render only the pixels (lattice_x + lattice_stride i, lattice_y +
  // lattice_stride j) of the width x height camera image, into a compact frame of
  // ceil((width - lattice_x) / stride) x ceil((height - lattice_y) / stride) pixels (0 <= x, y <
  // stride). Every ray is built from its full-image pixel coordinate by the full render's float
  // operations, so a lattice pixel is bit-identical to that pixel of the full render (progressive
  // refinement casts each ray once, ui/refinement.h). Stride 1 is the plain render.
  int lattice_stride = 1, lattice_x = 0, lattice_y = 0;
  // A band of that compact image: its rows [lattice_row0, lattice_row0 + lattice_rows) only
  // (lattice_rows = 0: to the bottom), into a frame of that many rows. Refinement renders the
  // full-resolution pass as bands (stride 1): coherent rays, unlike a fine lattice's.
  int lattice_row0 = 0, lattice_rows = 0;
  int lattice_width() const { return (width - lattice_x + lattice_stride - 1) / lattice_stride; }
  int lattice_height() const {
    const int rest = (height - lattice_y + lattice_stride - 1) / lattice_stride - lattice_row0;
    return lattice_rows > 0 && lattice_rows < rest ? lattice_rows : rest;
  }
  // One piece of a larger volume (distributed rendering, docs/paraview.md); boxes in world units
  // of this render (the piece's own box centred on the origin). Samples sit at t_enter + k d from
  // the ray's entry into `whole` (every piece of a ray samples the same positions), and this
  // piece composites the segments whose far sample lies in its half-open box own [lo, hi) (the
  // whole ray's partial last segment: its exit point). So the pieces' segments are those of the
  // whole volume's ray, each counted once. Give own's faces on the whole box's boundary an
  // infinite coordinate (a piece owns what leaves through them). A segment's near sample may lie
  // up to d outside own: the piece's data must reach that far (ghost levels), else it reads
  // samples clamped to its edge.
  struct Piece {
    Vec3 whole_lo, whole_hi, own_lo, own_hi;
  };
  std::optional<Piece> piece;
  // Gradient lighting (lighting.h), off by default.
  Shading shading;
  // Shading's precomputed gradients (PreparedVolume::shaded8/16) are used up to this many
  // bytes; above it, the analytic gradient of each trilinear cell (no extra memory).
  size_t gradient_budget = size_t(4) << 30;
};

// Premultiplied colour and opacity (= 1 - translucency) per pixel, row 0 at the top.
struct Frame {
  int width = 0, height = 0;
  std::vector<float> rgba;
  void resize(int w, int h) {
    width = w, height = h;
    rgba.assign(size_t(w) * size_t(h) * 4, 0.0f);
  }
  // Sets the size without clearing the pixels (a renderer overwrites them all): frames reused
  // across renders cost no zero-fill.
  void reshape(int w, int h) {
    width = w, height = h;
    rgba.resize(size_t(w) * size_t(h) * 4);
  }
  const float* pixel(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

struct RenderStats {
  double ms = 0;
  uint64_t samples = 0;          // trilinear samples taken
  double nominal_samples = 0;    // sum over pixels of in-box ray length / d
  Isa isa = Isa::scalar;
  bool cancelled = false;
};

// Cancels a frame in progress: render() checks once per tile whether *generation still equals
// `expected`, and stops early (stats.cancelled) when it does not.
struct CancelToken {
  const std::atomic<uint64_t>* generation = nullptr;
  uint64_t expected = 0;
  bool cancelled() const { return generation && generation->load(std::memory_order_relaxed) != expected; }
};

// The ESS screen coverage of a frame: kernel scratch, defined in kernel.h.
struct Coverage;

class Renderer {
 public:
  // threads = 0: one per hardware thread.
  explicit Renderer(int threads = 0);
  ~Renderer();
  // Throws Error when the options cannot be met (an ISA this CPU lacks, a method whose table the
  // scene lacks, an empty image).
  RenderStats render(const Scene& scene, const Camera& camera, const RenderOptions& opts, Frame& out,
                     const CancelToken* cancel = nullptr);
  int max_threads() const { return pool_.max_threads(); }

 private:
  struct alignas(64) Slot {  // per-thread counters, each written by one thread only
    uint64_t samples = 0;
    double nominal = 0;
    bool cancelled = false;
  };
  ThreadPool pool_;
  std::vector<Slot> slots_;         // reused: no allocation per frame
  std::unique_ptr<Coverage> coverage_;  // ESS screen coverage of the current frame (reused)
};

// One-shot convenience (a temporary pool).
RenderStats render_frame(const Scene& scene, const Camera& camera, const RenderOptions& opts, Frame& out);

}  // namespace tauview
