// Progressive refinement of one full-quality image (render_loop.h): coarse-to-fine passes over
// a nested pixel grid, each pixel cast once by the renderer's pixel lattice
// (RenderOptions::lattice_*), so the finished image is bit-identical to one full render.
//
// The plan: the grid of stride S (4, or coarser when the cost model says its 1/16 of the image
// would take longer than a chunk) first, then for each finer grid g = S/2 .. 1 the three
// lattices of stride 2g at offsets (g, 0), (0, g), (g, g) that complete it. A lattice the cost
// model predicts over the chunk budget is split into its four sub-lattices of twice the stride
// (again while needed, up to stride 32), so that a new image can be shown every chunk.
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

namespace tauview::ui {

struct LatticeChunk {
  int stride = 1, x = 0, y = 0;
  // The compact frame's size for a full image of w x h (0 when the lattice misses it).
  int width(int w) const { return x < w ? (w - x + stride - 1) / stride : 0; }
  int height(int h) const { return y < h ? (h - y + stride - 1) / stride : 0; }
};

inline constexpr int kMaxLatticeStride = 32;

// The chunks for a w x h image. cost: the model of the frames so far (not ready: the plain
// stride 4 / 2 / 1 plan); chunk_ms: the budget per chunk; step_factor as in the model.
std::vector<LatticeChunk> plan_refinement(int w, int h, const CostModel& cost, double chunk_ms);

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
  // complete_stride() > 0.
  void compose(Frame& out) const;
  // The image itself (complete(): the full render), and handing it over (for publishing).
  const Frame& pixels() const { return *image_; }
  std::shared_ptr<Frame> release() { return std::move(image_); }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  static constexpr int kGrids[] = {32, 16, 8, 4, 2, 1};
  int w_ = 0, h_ = 0;
  std::shared_ptr<Frame> image_;
  std::vector<uint8_t> cast_;  // per pixel: 1 when cast
  size_t exact_ = 0;
  size_t grid_cast_[6] = {}, grid_total_[6] = {};
};

}  // namespace tauview::ui
