#include "refinement.h"

#include <algorithm>
#include <cstring>

#include "error.h"

namespace tauview::ui {

namespace {

double chunk_pixels(const LatticeChunk& c, int w, int h) { return double(c.width(w)) * double(c.height(h)); }

// Appends c, or its four sub-lattices of twice the stride while c is predicted over budget.
void add_split(std::vector<LatticeChunk>& out, const LatticeChunk& c, int w, int h, const CostModel& cost,
               double chunk_ms) {
  if (chunk_pixels(c, w, h) <= 0) return;
  if (cost.ready() && c.stride * 2 <= kMaxLatticeStride && cost.predict(chunk_pixels(c, w, h)) > chunk_ms) {
    const int s = c.stride;
    for (int dy : {0, s})
      for (int dx : {0, s}) add_split(out, {2 * s, c.x + dx, c.y + dy}, w, h, cost, chunk_ms);
    return;
  }
  out.push_back(c);
}

}  // namespace

std::vector<LatticeChunk> plan_refinement(int w, int h, const CostModel& cost, double chunk_ms) {
  std::vector<LatticeChunk> plan;
  int first = 4;
  while (cost.ready() && first < kMaxLatticeStride && cost.predict(chunk_pixels({first, 0, 0}, w, h)) > chunk_ms)
    first *= 2;
  plan.push_back({first, 0, 0});
  for (int g = first / 2; g >= 1; g /= 2)
    for (auto [x, y] : {std::pair{g, 0}, {0, g}, {g, g}}) add_split(plan, {2 * g, x, y}, w, h, cost, chunk_ms);
  return plan;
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
  size_t added = 0;
  for (int j = 0; j < ch; ++j) {
    const int y = c.y + c.stride * j;
    const float* src = compact.pixel(0, j);
    for (int i = 0; i < cw; ++i) {
      const size_t p = size_t(y) * size_t(w_) + size_t(c.x + c.stride * i);
      std::memcpy(&image_->rgba[p * 4], src + size_t(i) * 4, 4 * sizeof(float));
      if (!cast_[p]) cast_[p] = 1, ++added;
    }
  }
  exact_ += added;
  // All of a chunk's pixels lie on grid g or none do (its stride is a multiple of every grid
  // it can lie on, and the offsets decide).
  for (size_t i = 0; i < std::size(kGrids); ++i) {
    const int g = kGrids[i];
    if (c.stride % g == 0 && c.x % g == 0 && c.y % g == 0) grid_cast_[i] += added;
  }
}

int RefineImage::complete_stride() const {
  int best = 0;
  for (size_t i = 0; i < std::size(kGrids); ++i)
    if (grid_total_[i] > 0 && grid_cast_[i] >= grid_total_[i]) best = kGrids[i];
  return best;
}

void RefineImage::compose(Frame& out) const {
  const int g = complete_stride();
  TAUVIEW_CHECK(g > 0);
  out.reshape(w_, h_);
  const float* img = image_->rgba.data();
  if (g == 1) {
    std::memcpy(out.rgba.data(), img, image_->rgba.size() * sizeof(float));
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
  for (int y = 0; y < h_; ++y) {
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
}

}  // namespace tauview::ui
