// A persistent pool of worker threads. run() hands out indices 0..count-1 to the calling thread
// plus `threads - 1` workers and returns when all are done. No allocation per call.
//
// Scheduling: each thread owns a contiguous range of indices (count / threads of them) and takes
// them in order from its front; a thread whose range is empty steals one index at a time from the
// back of the fullest remaining range. Neighbouring indices are neighbouring image tiles, which
// read neighbouring parts of the volume: with a shared counter the two threads of a 2-core
// machine interleaved tiles and each lost its cache locality (25% more work per thread on the
// Table 1 scene, measured); with ranges each thread walks its own part of the image.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tauview {

// Lowers the calling thread's scheduling priority by `nice` steps (Linux: adds to its nice value,
// at most 19; the threads it creates afterwards inherit the value, so a thread that lowers
// itself before building its ThreadPool runs the pool's workers at it too). The viewer's render
// loop does this so that on 2 cores the UI thread's short jobs (a TF edit's bake, the UI's
// frame) take a core at once instead of waiting behind the render threads (docs/viewer.md).
// nice <= 0: nothing. False where unsupported or refused.
bool lower_this_thread_priority(int nice);
// The calling thread's nice value (0 where unsupported).
int this_thread_nice();

class ThreadPool {
 public:
  // workers < 0: hardware_concurrency() - 1 (the caller is the remaining thread).
  explicit ThreadPool(int workers = -1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Total threads run() may use (workers + the caller).
  int max_threads() const { return int(workers_.size()) + 1; }
  using Fn = std::function<void(int, int)>;
  // fn(index, thread_slot) for every index in [0, count), on at most `threads` threads
  // (0 = all); thread_slot is in [0, threads). With a prologue, the same threads first run
  // prologue(part, thread_slot) for every part in [0, parts) (handed out one at a time) and
  // start on fn only when every part is done: a parallel first phase without a second wake-up.
  void run(int count, int threads, const Fn& fn, int parts = 0, const Fn* prologue = nullptr);

  static int hardware_threads();

 private:
  // One thread's remaining indices [front, back), packed so that the owner (front) and thieves
  // (back) update it with one compare-and-swap. A cache line each.
  struct alignas(64) Range {
    std::atomic<uint64_t> bounds{0};  // low 32 bits: front; high 32 bits: back
  };

  void worker_main(int slot);
  void work(int slot);
  void run_prologue(int slot);
  bool take_own(int slot, int& index);
  bool steal(int& index);

  std::vector<std::thread> workers_;
  std::vector<Range> ranges_;  // one per thread slot
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  uint64_t generation_ = 0;
  bool stop_ = false;
  // Current job (valid while a generation runs).
  const Fn* fn_ = nullptr;
  const Fn* prologue_ = nullptr;
  int parts_ = 0;
  std::atomic<int> next_part_{0}, parts_done_{0};
  int threads_ = 0;         // slots taking part in the current job
  int active_workers_ = 0;  // workers taking part in the current job
  int pending_ = 0;         // workers that have not finished the current job
  std::mutex run_mutex_;    // one run() at a time
};

}  // namespace tauview
