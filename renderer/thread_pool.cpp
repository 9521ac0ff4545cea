#include "thread_pool.h"

#include <algorithm>
#include <cerrno>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace tauview {

namespace {
uint64_t pack(uint32_t front, uint32_t back) { return uint64_t(back) << 32 | front; }
uint32_t front_of(uint64_t b) { return uint32_t(b); }
uint32_t back_of(uint64_t b) { return uint32_t(b >> 32); }
}  // namespace

int this_thread_nice() {
#if defined(__linux__)
  // On Linux PRIO_PROCESS with a thread id is that one thread's nice value (not POSIX's process).
  errno = 0;
  const int n = getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)));
  return n == -1 && errno ? 0 : n;
#else
  return 0;
#endif
}

bool lower_this_thread_priority(int nice) {
  if (nice <= 0) return true;
#if defined(__linux__)
  return setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), std::min(19, this_thread_nice() + nice)) == 0;
#else
  return false;
#endif
}

int ThreadPool::hardware_threads() { return std::max(1, int(std::thread::hardware_concurrency())); }

ThreadPool::ThreadPool(int workers) {
  if (workers < 0) workers = hardware_threads() - 1;
  ranges_ = std::vector<Range>(size_t(workers) + 1);
  for (int i = 0; i < workers; ++i) workers_.emplace_back([this, i] { worker_main(i + 1); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

bool ThreadPool::take_own(int slot, int& index) {
  std::atomic<uint64_t>& r = ranges_[size_t(slot)].bounds;
  uint64_t b = r.load(std::memory_order_relaxed);
  while (front_of(b) < back_of(b)) {
    if (r.compare_exchange_weak(b, pack(front_of(b) + 1, back_of(b)), std::memory_order_relaxed)) {
      index = int(front_of(b));
      return true;
    }
  }
  return false;
}

bool ThreadPool::steal(int& index) {
  for (;;) {
    int victim = -1;
    uint32_t most = 0;
    for (int s = 0; s < threads_; ++s) {
      uint64_t b = ranges_[size_t(s)].bounds.load(std::memory_order_relaxed);
      if (front_of(b) < back_of(b) && back_of(b) - front_of(b) > most) most = back_of(b) - front_of(b), victim = s;
    }
    if (victim < 0) return false;  // every range is empty: the job is handed out
    std::atomic<uint64_t>& r = ranges_[size_t(victim)].bounds;
    uint64_t b = r.load(std::memory_order_relaxed);
    if (front_of(b) < back_of(b) &&
        r.compare_exchange_weak(b, pack(front_of(b), back_of(b) - 1), std::memory_order_relaxed)) {
      index = int(back_of(b) - 1);
      return true;
    }
  }
}

void ThreadPool::run_prologue(int slot) {
  for (int p; (p = next_part_.fetch_add(1, std::memory_order_relaxed)) < parts_;) {
    (*prologue_)(p, slot);
    parts_done_.fetch_add(1, std::memory_order_release);
  }
  // The parts still running are short (a frame's first phase): spin rather than sleep.
  for (int spins = 0; parts_done_.load(std::memory_order_acquire) < parts_; ++spins) {
    if (spins < 4096) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
}

void ThreadPool::work(int slot) {
  if (parts_ > 0) run_prologue(slot);
  int i = 0;
  while (take_own(slot, i) || steal(i)) (*fn_)(i, slot);
}

void ThreadPool::worker_main(int slot) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (slot > active_workers_) continue;  // not needed for this job
    }
    work(slot);
    std::lock_guard lock(mutex_);
    if (--pending_ == 0) done_.notify_one();
  }
}

void ThreadPool::run(int count, int threads, const Fn& fn, int parts, const Fn* prologue) {
  if (!prologue) parts = 0;
  if (count <= 0 && parts <= 0) return;
  std::lock_guard run_lock(run_mutex_);
  if (threads <= 0) threads = max_threads();
  threads = std::clamp(threads, 1, max_threads());
  int helpers = std::min(threads - 1, std::max(count, parts) - 1);
  if (helpers == 0) {
    for (int p = 0; p < parts; ++p) (*prologue)(p, 0);
    for (int i = 0; i < count; ++i) fn(i, 0);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    fn_ = &fn;
    prologue_ = prologue;
    parts_ = parts;
    next_part_.store(0, std::memory_order_relaxed);
    parts_done_.store(0, std::memory_order_relaxed);
    threads_ = helpers + 1;
    for (int s = 0; s < threads_; ++s) {
      const uint64_t front = uint64_t(count) * uint64_t(s) / uint64_t(threads_);
      const uint64_t back = uint64_t(count) * uint64_t(s + 1) / uint64_t(threads_);
      ranges_[size_t(s)].bounds.store(pack(uint32_t(front), uint32_t(back)), std::memory_order_relaxed);
    }
    active_workers_ = helpers;
    pending_ = helpers;
    ++generation_;
  }
  wake_.notify_all();
  work(0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  fn_ = prologue_ = nullptr;
  parts_ = 0;
}

}  // namespace tauview
