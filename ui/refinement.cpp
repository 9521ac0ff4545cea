#include "refinement.h"

#include <algorithm>
#include <cstring>

#include "error.h"
#include "frame_pool.h"

namespace tauview::ui {

std::vector<LatticeChunk> plan_refinement(int w, int h, const CostModel& lattice, const CostModel& band,
                                          double chunk_ms, double whole_ms) {
  std::vector<LatticeChunk> plan;
  const double full = double(w) * double(h);
  if (band.ready() && band.predict(full) <= std::max(chunk_ms, whole_ms)) {
    plan.push_back({1, 0, 0, 0, 0});  // the whole image fits a chunk: nothing to refine through
    return plan;
  }
  if (!band.ready()) {
    // No cost model (the first view of a volume): chunks cannot be sized, and bands planned from
    // the grid's time alone came out many and small (its scattered rays cost 3-5x a coherent
    // frame's per pixel): the final image took 4-5x one render. A stride-8 grid to show at once
    // (1/64 of the rays, about 7% of a render), then the whole image in one render.
    plan.push_back({kMaxLatticeStride, 0, 0});
    plan.push_back({1, 0, 0, 0, 0});
    return plan;
  }
  // The base grid: stride 4, coarser while its chunk would take longer than a chunk and its
  // pixels still outweigh the fixed cost.
  int first = 4;
  auto px = [&](int s) { return double(LatticeChunk{s, 0, 0}.width(w)) * LatticeChunk{s, 0, 0}.height(h); };
  while (lattice.ready() && first < kMaxLatticeStride && lattice.predict(px(first)) > chunk_ms &&
         lattice.per_pixel_ms() * px(first) / 4 > 3 * lattice.fixed_ms())
    first *= 2;
  plan.push_back({first, 0, 0});
  // Then bands (every pixel's work 1: the loop plans them again from the base grid's image).
  for (const LatticeChunk& c : plan_bands(std::vector<double>(size_t(h), double(w)), 0, band, chunk_ms))
    plan.push_back(c);
  return plan;
}

std::vector<LatticeChunk> plan_bands(const std::vector<double>& row_work, int row_begin, const CostModel& band,
                                     double chunk_ms) {
  std::vector<LatticeChunk> plan;
  const int h = int(row_work.size());
  for (int y = std::max(0, row_begin); y < h;) {
    // Whole tile rows while the band stays predicted within the chunk (one at least).
    int rows = std::min(kBandRowMultiple, h - y);
    double work = 0;
    for (int k = 0; k < rows; ++k) work += row_work[size_t(y + k)];
    while (y + rows < h && band.ready()) {
      const int more = std::min(kBandRowMultiple, h - y - rows);
      double add = 0;
      for (int k = 0; k < more; ++k) add += row_work[size_t(y + rows + k)];
      if (band.predict(work + add) > chunk_ms) break;
      rows += more, work += add;
    }
    if (!band.ready()) rows = std::min(h - y, std::max(kBandRowMultiple, (h + kDefaultBands - 1) / kDefaultBands / kBandRowMultiple * kBandRowMultiple));
    plan.push_back({1, 0, 0, y, rows});
    y += rows;
  }
  return plan;
}

std::vector<double> RefineImage::row_work() const {
  const int g = complete_stride();
  TAUVIEW_CHECK(g > 0);
  std::vector<double> out(size_t(h_), 0.0);
  for (int y = 0; y < h_; ++y) {
    const float* row = image_->rgba.data() + size_t((y / g) * g) * size_t(w_) * 4;
    double work = 0;
    for (int x = 0; x < w_; x += g) work += row[size_t(x) * 4 + 3] > 0 ? 1.0 : kEmptyRayWork;
    out[size_t(y)] = work * g;
  }
  return out;
}

void RefineImage::reset(int w, int h, std::shared_ptr<Frame> storage) {
  TAUVIEW_CHECK(storage && w > 0 && h > 0);
  w_ = w, h_ = h;
  image_ = std::move(storage);
  image_->reshape(w, h);
  cast_.assign(size_t(w) * size_t(h), 0);
  exact_ = 0;
  for (size_t i = 0; i < std::size(kGrids); ++i) {
    const int g = kGrids[i];
    grid_cast_[i] = 0;
    grid_total_[i] = size_t((w + g - 1) / g) * size_t((h + g - 1) / g);
  }
}

void RefineImage::add(const LatticeChunk& c, const Frame& compact) {
  const int cw = c.width(w_), ch = c.height(h_);
  TAUVIEW_CHECK(compact.width == cw && compact.height == ch);
  for (int j = 0; j < ch; ++j) {
    const int y = c.y + c.stride * (c.row0 + j);
    const float* src = compact.pixel(0, j);
    if (c.stride == 1 && c.x == 0) {  // a band row: one copy
      std::memcpy(&image_->rgba[size_t(y) * size_t(w_) * 4], src, size_t(cw) * 4 * sizeof(float));
    } else {
      for (int i = 0; i < cw; ++i)
        std::memcpy(&image_->rgba[(size_t(y) * size_t(w_) + size_t(c.x + c.stride * i)) * 4], src + size_t(i) * 4,
                    4 * sizeof(float));
    }
    // The newly cast pixels, and the grids they lie on (a band casts the base grid's again).
    uint8_t* cast = cast_.data() + size_t(y) * size_t(w_);
    for (int i = 0; i < cw; ++i) {
      const int x = c.x + c.stride * i;
      if (cast[x]) continue;
      cast[x] = 1, ++exact_;
      const int m = x | y;  // the grids are powers of two
      for (size_t k = 0; k < std::size(kGrids); ++k) grid_cast_[k] += (m & (kGrids[k] - 1)) == 0;
    }
  }
}

int RefineImage::complete_stride() const {
  int best = 0;
  for (size_t i = 0; i < std::size(kGrids); ++i)
    if (grid_total_[i] > 0 && grid_cast_[i] >= grid_total_[i]) best = kGrids[i];
  return best;
}

void RefineImage::compose(Frame& out, ThreadPool* pool, const CancelToken* cancel) const {
  const int g = complete_stride();
  TAUVIEW_CHECK(g > 0);
  out.reshape(w_, h_);
  const float* img = image_->rgba.data();
  const size_t row_floats = size_t(w_) * 4;
  if (g == 1) {
    for_row_pieces(h_, pool, [&](int y0, int y1) {
      if (cancel && cancel->cancelled()) return;
      std::memcpy(out.rgba.data() + size_t(y0) * row_floats, img + size_t(y0) * row_floats,
                  size_t(y1 - y0) * row_floats * sizeof(float));
    });
    return;
  }
  // Bilinear between the grid points around each pixel (the last grid column/row repeats at
  // the right and bottom edges, where the next grid point lies outside the image).
  const int last_x = ((w_ - 1) / g) * g, last_y = ((h_ - 1) / g) * g;
  const size_t n = static_cast<size_t>(w_);
  std::vector<int> x0(n), x1(n);
  std::vector<float> fx(n);
  for (int x = 0; x < w_; ++x) {
    x0[size_t(x)] = (x / g) * g;
    x1[size_t(x)] = std::min(x0[size_t(x)] + g, last_x);
    fx[size_t(x)] = x1[size_t(x)] > x0[size_t(x)] ? float(x - x0[size_t(x)]) / float(g) : 0.0f;
  }
  for_row_pieces(h_, pool, [&](int ya, int yb) {
    if (cancel && cancel->cancelled()) return;
    for (int y = ya; y < yb; ++y) {
      const int y0 = (y / g) * g, y1 = std::min(y0 + g, last_y);
      const float fy = y1 > y0 ? float(y - y0) / float(g) : 0.0f;
      const float* r0 = img + size_t(y0) * size_t(w_) * 4;
      const float* r1 = img + size_t(y1) * size_t(w_) * 4;
      float* dst = out.rgba.data() + size_t(y) * size_t(w_) * 4;
      const uint8_t* cast = cast_.data() + size_t(y) * size_t(w_);
      const float* row = img + size_t(y) * size_t(w_) * 4;
      for (int x = 0; x < w_; ++x, dst += 4) {
        if (cast[x]) {
          std::memcpy(dst, row + size_t(x) * 4, 4 * sizeof(float));
          continue;
        }
        const float* a = r0 + size_t(x0[size_t(x)]) * 4;
        const float* b = r0 + size_t(x1[size_t(x)]) * 4;
        const float* c = r1 + size_t(x0[size_t(x)]) * 4;
        const float* d = r1 + size_t(x1[size_t(x)]) * 4;
        const float f = fx[size_t(x)];
        for (int k = 0; k < 4; ++k) {
          const float top = a[k] + f * (b[k] - a[k]), bottom = c[k] + f * (d[k] - c[k]);
          dst[k] = top + fy * (bottom - top);
        }
      }
    }
  });
}

}  // namespace tauview::ui
