// Progressive refinement of one full-quality image (render_loop.h), each pixel cast by the
// renderer's pixel lattice (RenderOptions::lattice_*), so the finished image is bit-identical to
// one full render.
//
// The plan: the first view of a volume (no cost model yet), a stride-8 grid and then one render
// of the whole image. When the cost model says the whole image fits one chunk, one render of it. Else the
// grid of stride S (4, or 8 when its 1/16 of the image would take longer than a chunk) first,
// then the full-resolution image in bands of rows (stride 1, each sized by the cost model to fit
// a chunk, whole tile rows) from top to bottom, so that a new image can be shown every chunk.
// Why bands and not the finer lattices (stride 2, then 1) of a nested grid: a lattice's rays are
// scattered over S times the screen, and its packets lose their coherence (longer rays per
// packet, looser ESS coverage blocks): on bonsai at 875x756 the 4 stride-2 lattices cost 1.45x
// one full render, the 16 stride-4 ones 2.7x, the 64 stride-8 ones 4.6x (2.4x-3.1x on a 512^3
// volume). A band is as coherent as the full render; it casts again the 1/S^2 of its pixels the
// base grid already has (6% at S = 4).
//
// The shown image: every cast pixel exactly, the others bilinear from the finest grid that is
// complete (so each image has at least the exact pixels of the one before, and never a coarser
// base grid). Nothing is shown before the first grid is complete.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "frame_governor.h"
#include "render.h"
#include "thread_pool.h"

namespace tauview::ui {

struct LatticeChunk {
  int stride = 1, x = 0, y = 0;
  int row0 = 0, rows = 0;  // a band: the lattice's rows [row0, row0 + rows) only (rows 0: all)
  // The compact frame's size for a full image of w x h (0 when the chunk misses it).
  int width(int w) const { return x < w ? (w - x + stride - 1) / stride : 0; }
  int height(int h) const {
    const int rest = (y < h ? (h - y + stride - 1) / stride : 0) - row0;
    return rest <= 0 ? 0 : rows > 0 && rows < rest ? rows : rest;
  }
};

inline constexpr int kMaxLatticeStride = 8;
inline constexpr int kBandRowMultiple = 16;  // the renderer's tile rows
inline constexpr int kDefaultBands = 4;      // without a cost model

// The chunks for a w x h image. lattice: the model of base-grid chunks (in pixels); band: the
// model of full-resolution renders (not ready: the first view, a stride-8 grid then one render
// of the whole image); chunk_ms: the budget per chunk; whole_ms: the most one render of the
// whole image may take (it needs no composing: default chunk_ms).
std::vector<LatticeChunk> plan_refinement(int w, int h, const CostModel& lattice, const CostModel& band,
                                          double chunk_ms, double whole_ms = 0);

// Bands of whole tile rows from row_begin to the bottom, each predicted by `band` (whose work is
// in row_work's units) to fit chunk_ms, at least one tile row each. row_work: per image row.
std::vector<LatticeChunk> plan_bands(const std::vector<double>& row_work, int row_begin, const CostModel& band,
                                     double chunk_ms);

// The work of a pixel whose base-grid ray saw nothing (ESS skips it almost for free), relative
// to one that did: measured on bonsai, an empty band of rows costs about 1% of a full one.
inline constexpr double kEmptyRayWork = 0.05;

class RefineImage {
 public:
  // Starts a new image of w x h in `storage` (a reused frame; its pixels need not be clear):
  // no pixel cast.
  void reset(int w, int h, std::shared_ptr<Frame> storage);
  // Scatters a chunk's compact frame (chunk.width(w) x chunk.height(h)) into the image.
  void add(const LatticeChunk& chunk, const Frame& compact);
  // The finest grid stride whose pixels are all cast (0: none yet; 1: the image is complete).
  int complete_stride() const;
  bool complete() const { return exact_ == size_t(w_) * size_t(h_); }
  double exact_fraction() const { return w_ && h_ ? double(exact_) / (double(w_) * h_) : 0; }
  size_t exact_pixels() const { return exact_; }
  // The image to show (w x h): cast pixels as rendered, the rest interpolated. Needs
  // complete_stride() > 0. With a pool, rows in parallel (the same bits). With a cancel token,
  // pieces of rows not started when it is cancelled are skipped (the image is then unfinished:
  // the caller drops it), so input during a compose waits for a piece, not the whole image.
  void compose(Frame& out, ThreadPool* pool = nullptr, const CancelToken* cancel = nullptr) const;
  // Per image row, the work of casting it (in pixels): from the finest complete grid, a pixel
  // counts 1 where the nearest grid ray in its row saw something (alpha > 0), else
  // kEmptyRayWork. Needs complete_stride() > 0.
  std::vector<double> row_work() const;
  // The image itself (complete(): the full render), and handing it over (for publishing).
  const Frame& pixels() const { return *image_; }
  std::shared_ptr<Frame> release() { return std::move(image_); }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  static constexpr int kGrids[] = {8, 4, 2, 1};
  int w_ = 0, h_ = 0;
  std::shared_ptr<Frame> image_;
  std::vector<uint8_t> cast_;  // per pixel: 1 when cast
  size_t exact_ = 0;
  size_t grid_cast_[4] = {}, grid_total_[4] = {};
};

}  // namespace tauview::ui
