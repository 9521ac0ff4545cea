#include "render_thread.h"

#include <chrono>

#include "error.h"
#include "frame_pool.h"

namespace tauview::ui {

RenderThread::RenderThread(std::function<void()> on_publish)
    : on_publish_(std::move(on_publish)), thread_([this] { run(); }) {}

RenderThread::~RenderThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  thread_.join();
}

void RenderThread::submit(RenderRequest request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = std::move(request);
    has_pending_ = true;
    // Under the lock, so the render thread reads a generation that matches what it took.
    generation_.fetch_add(1);
  }
  wake_.notify_one();
}

PublishedFrame RenderThread::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

bool RenderThread::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return has_pending_ || rendering_;
}

bool RenderThread::wait_idle(double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [&] { return !has_pending_ && !rendering_; });
}

void RenderThread::run() {
  std::unique_ptr<Renderer> renderer;
  int renderer_threads = -1;
  // Frames come back to the pool when the UI drops them: no allocation and zero-fill of a new
  // frame per render (the renderer writes every pixel).
  FramePool pool;
  for (;;) {
    RenderRequest req;
    uint64_t gen;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || has_pending_; });
      if (stop_) return;
      req = std::move(pending_);
      pending_ = {};
      has_pending_ = false;
      rendering_ = true;
      gen = generation_.load();
    }
    // The pool size is fixed per Renderer: rebuild it when the thread count changes.
    if (!renderer || renderer_threads != req.options.threads) {
      renderer = std::make_unique<Renderer>(req.options.threads);
      renderer_threads = req.options.threads;
    }
    const int w = req.options.width, h = req.options.height;
    const bool sane = w > 0 && h > 0 && w <= 16384 && h <= 16384 && req.options.lattice_stride == 1;
    std::shared_ptr<Frame> frame = sane ? pool.acquire(w, h) : std::make_shared<Frame>();  // else render() throws
    CancelToken cancel{&generation_, gen};
    RenderStats stats;
    std::string error;
    try {
      if (!req.scene) throw Error("no scene to render");
      stats = renderer->render(*req.scene, req.camera, req.options, *frame, &cancel);
    } catch (const std::exception& e) {
      error = e.what();
    }
    bool publish = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stats.cancelled) {
        cancelled_.fetch_add(1);
      } else if (!error.empty()) {
        published_.error = error;
        published_.tag = req.tag;
        ++published_.serial;
        publish = true;
      } else {
        published_.frame = std::move(frame);
        published_.stats = stats;
        published_.tag = req.tag;
        published_.error.clear();
        ++published_.serial;
        publish = true;
      }
    }
    // Wake the UI before reporting idle, so a caller that waited for idle has been woken too.
    if (publish && on_publish_) on_publish_();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      rendering_ = false;
      if (!has_pending_) idle_.notify_all();
    }
  }
}

}  // namespace tauview::ui
