// Reused frame buffers for a render loop: a render takes a frame from the pool instead of
// allocating (and zero-filling) a new one; publishing hands out shared const references, and a
// frame returns to the pool when its last reference is dropped, on whichever thread drops it.
// The pool's mutex orders the reader's last use before the next render into the same buffer.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "render.h"

namespace tauview::ui {

class FramePool {
 public:
  // A frame of w x h (contents unspecified) that returns to the pool when released.
  std::shared_ptr<Frame> acquire(int w, int h) {
    std::unique_ptr<Frame> f;
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      if (!state_->free.empty()) {
        f = std::move(state_->free.back());
        state_->free.pop_back();
      }
    }
    if (!f) f = std::make_unique<Frame>();
    f->reshape(w, h);
    // The deleter holds the pool's state, so frames outliving the pool are simply freed.
    std::shared_ptr<State> st = state_;
    return std::shared_ptr<Frame>(f.release(), [st](Frame* p) {
      std::unique_ptr<Frame> owned(p);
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
    std::vector<std::unique_ptr<Frame>> free;
  };
  std::shared_ptr<State> state_ = std::make_shared<State>();
};

}  // namespace tauview::ui
