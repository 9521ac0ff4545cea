// Reused frame buffers for a render loop: a render takes a frame from the pool instead of
// allocating (and zero-filling) a new one; publishing hands out shared const references, and a
// frame returns to the pool when its last reference is dropped, on whichever thread drops it.
// The pool's mutex orders the reader's last use before the next render into the same buffer.
//
// Also the 8-bit copy of a frame that the display uploads (Frame8, to_rgba8): converted on the
// render loop's thread, so the UI thread uploads a quarter of the bytes and converts nothing
// (under llvmpipe the UI shares the two cores with the renderer).
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "render.h"
#include "thread_pool.h"

namespace tauview::ui {

// Premultiplied colour and opacity in 8 bits per channel, row 0 at the top (as Frame).
struct Frame8 {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
  void reshape(int w, int h) {
    width = w, height = h;
    rgba.resize(size_t(w) * size_t(h) * 4);
  }
};

// Rows per piece of work when a pool splits an image (each row is independent: bit-identical).
inline constexpr int kRowsPerPiece = 16;

// Runs fn(y0, y1) over [0, h) in pieces of kRowsPerPiece rows, on the pool's threads (or here).
template <class Fn>
void for_row_pieces(int h, ThreadPool* pool, const Fn& fn) {
  const int pieces = (h + kRowsPerPiece - 1) / kRowsPerPiece;
  if (!pool || pieces < 2) return fn(0, h);
  const ThreadPool::Fn f = [&](int i, int) { fn(i * kRowsPerPiece, std::min(h, (i + 1) * kRowsPerPiece)); };
  pool->run(pieces, 0, f);
}

// Each channel clamped to [0, 1] and rounded to the nearest of 0..255 (NaN gives 0). With a
// pool, rows in parallel (the same bytes).
inline void to_rgba8(const Frame& f, Frame8& out, ThreadPool* pool = nullptr) {
  out.reshape(f.width, f.height);
  const size_t row = size_t(f.width) * 4;
  for_row_pieces(f.height, pool, [&](int y0, int y1) {
    const float* src = f.rgba.data() + size_t(y0) * row;
    uint8_t* dst = out.rgba.data() + size_t(y0) * row;
    const size_t n = size_t(y1 - y0) * row;
    for (size_t i = 0; i < n; ++i) {
      const float v = src[i] * 255.0f + 0.5f;
      // (a NaN fails both comparisons: 0)
      dst[i] = v >= 255.0f ? uint8_t(255) : v > 0.0f ? uint8_t(v) : uint8_t(0);
    }
  });
}

template <class T>
class BufferPool {
 public:
  // A buffer of w x h (contents unspecified) that returns to the pool when released.
  std::shared_ptr<T> acquire(int w, int h) {
    std::unique_ptr<T> f;
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      if (!state_->free.empty()) {
        f = std::move(state_->free.back());
        state_->free.pop_back();
      }
    }
    if (!f) f = std::make_unique<T>();
    f->reshape(w, h);
    // The deleter holds the pool's state, so frames outliving the pool are simply freed.
    std::shared_ptr<State> st = state_;
    return std::shared_ptr<T>(f.release(), [st](T* p) {
      std::unique_ptr<T> owned(p);
      std::lock_guard<std::mutex> lock(st->mutex);
      if (st->free.size() < kKeep) st->free.push_back(std::move(owned));
    });
  }
  size_t free_count() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->free.size();
  }

 private:
  static constexpr size_t kKeep = 6;  // published + in flight + refinement image + spares
  struct State {
    std::mutex mutex;
    std::vector<std::unique_ptr<T>> free;
  };
  std::shared_ptr<State> state_ = std::make_shared<State>();
};

using FramePool = BufferPool<Frame>;
using Frame8Pool = BufferPool<Frame8>;

}  // namespace tauview::ui
