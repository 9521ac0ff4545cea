// ThreadPool: every index runs exactly once whatever the thread count, threads start on their
// own contiguous ranges, and idle threads steal so that one slow thread does not hold the job.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "thread_pool.h"

namespace tauview {
namespace {

TEST(ThreadPool, EveryIndexRunsExactlyOnce) {
  ThreadPool pool(3);
  for (int threads : {0, 1, 2, 3, 4, 9})
    for (int count : {1, 2, 3, 5, 64, 257}) {
      std::vector<std::atomic<int>> hits(static_cast<size_t>(count));
      std::atomic<int> bad_slot{0};
      const int used = threads <= 0 ? pool.max_threads() : std::min(threads, pool.max_threads());
      pool.run(count, threads, [&](int i, int slot) {
        if (slot < 0 || slot >= used) bad_slot++;
        hits[size_t(i)]++;
      });
      for (int i = 0; i < count; ++i) ASSERT_EQ(hits[size_t(i)].load(), 1) << "threads " << threads << " count " << count << " index " << i;
      EXPECT_EQ(bad_slot.load(), 0);
    }
}

TEST(ThreadPool, ThreadsTakeTheirOwnRangeInOrderAndStealFromTheBack) {
  ThreadPool pool(1);
  for (int job = 0; job < 50; ++job) {
    std::vector<int> seq[2];
    pool.run(100, 2, [&](int i, int slot) { seq[slot].push_back(i); });
    ASSERT_EQ(seq[0].size() + seq[1].size(), 100u);
    for (int s = 0; s < 2; ++s) {
      const int lo = s * 50, hi = lo + 50;
      int next_own = lo, last_stolen = 100;
      for (int i : seq[s]) {
        if (i >= lo && i < hi) {
          EXPECT_EQ(i, next_own) << "slot " << s << " takes its own range front to back";
          next_own = i + 1;
        } else {
          EXPECT_LT(i, last_stolen) << "slot " << s << " steals from the back";
          last_stolen = i;
        }
      }
    }
  }
}

TEST(ThreadPool, IdleThreadsStealFromASlowOne) {
  ThreadPool pool(1);
  std::vector<int> owner(64, -1);
  pool.run(64, 2, [&](int i, int slot) {
    if (slot == 0 && i == 0) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    owner[size_t(i)] = slot;
  });
  // While slot 0 sleeps on index 0, slot 1 finishes its half (32..63) and steals slot 0's from
  // the back: nearly all of 1..31 are its.
  int stolen = 0;
  for (int i = 1; i < 32; ++i) stolen += owner[size_t(i)] == 1;
  EXPECT_GE(stolen, 25);
  for (int i = 32; i < 64; ++i) EXPECT_EQ(owner[size_t(i)], 1) << i;
}

TEST(ThreadPool, RunsBackToBackJobs) {
  ThreadPool pool(2);
  std::atomic<long> sum{0};
  for (int job = 0; job < 500; ++job) pool.run(7, 0, [&](int i, int) { sum += i; });
  EXPECT_EQ(sum.load(), 500L * 21);
}

TEST(ThreadPool, EveryProloguePartFinishesBeforeTheFirstIndex) {
  ThreadPool pool(2);
  for (int threads : {1, 2, 3})
    for (int parts : {1, 2, 5}) {
      std::vector<std::atomic<int>> part_hits(static_cast<size_t>(parts));
      std::atomic<int> parts_done{0}, early{0}, indices{0};
      const ThreadPool::Fn prologue = [&](int p, int) {
        std::this_thread::sleep_for(std::chrono::milliseconds(p == 0 ? 20 : 1));  // one slow part
        part_hits[size_t(p)]++;
        parts_done++;
      };
      pool.run(
          40, threads,
          [&](int, int) {
            if (parts_done.load() != parts) early++;
            indices++;
          },
          parts, &prologue);
      for (int p = 0; p < parts; ++p) EXPECT_EQ(part_hits[size_t(p)].load(), 1) << "part " << p;
      EXPECT_EQ(early.load(), 0) << "threads " << threads << " parts " << parts;
      EXPECT_EQ(indices.load(), 40);
    }
}

TEST(ThreadPool, APoolMadeByALoweredThreadRunsEveryWorkerAtItsPriority) {
  // The viewer's render loop lowers its own thread and then makes the renderer's pool: every
  // worker must run at the lowered priority, and only that thread (not the process) is lowered.
  const int base = this_thread_nice();
  if (base > 19 - 3) GTEST_SKIP() << "already at nice " << base;
  std::vector<int> seen(3, -100);
  int lowered = -100;
  bool ok = false;
  std::thread t([&] {
    ok = lower_this_thread_priority(3);
    lowered = this_thread_nice();
    ThreadPool pool(2);
    // Each slot records its nice at its first index and waits there until every slot has (so
    // none can take the whole job before a sleeping worker wakes): all three take part.
    std::atomic<int> arrived{0};
    pool.run(3 * 32, 3, [&](int, int slot) {
      if (seen[size_t(slot)] != -100) return;
      seen[size_t(slot)] = this_thread_nice();
      arrived++;
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (arrived.load() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    });
  });
  t.join();
  ASSERT_TRUE(ok);
  EXPECT_EQ(lowered, base + 3);
  for (int slot = 0; slot < 3; ++slot) EXPECT_EQ(seen[size_t(slot)], base + 3) << "slot " << slot;
  EXPECT_EQ(this_thread_nice(), base);  // the caller of the test is untouched
  EXPECT_TRUE(lower_this_thread_priority(0));
  EXPECT_EQ(this_thread_nice(), base);
}

}  // namespace
}  // namespace tauview
