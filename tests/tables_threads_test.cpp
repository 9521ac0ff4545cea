// The 2D tables' kept storage (tables.cpp) under threads: bakes on several threads, each
// dropping tables another thread baked (the viewer's pattern: baked on the UI thread, dropped
// where the last frame holding them ends), give the tables of a single-threaded bake bit for
// bit. Labelled threads, so CI's TSan pass checks the store's locking.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "tables.h"

namespace tauview {
namespace {

bool same_bits(const std::vector<Rgba>& a, const std::vector<Rgba>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Rgba)) == 0;
}

TEST(TableStore, BakesAndDropsOnSeveralThreadsGiveTheSameTables) {
  TransferFunction tf;
  tf.opacity = {{0, 0}, {90, 0.2}, {160, 0.9}, {255, 0.4}};
  tf.color = {{0, 1, 0, 0}, {128, 0.1, 0.9, 0.3}, {255, 0.2, 0.3, 1}};
  BakeParams p;
  p.full_table = p.full_back_table = true;
  p.step = 0.9;
  const BakedTables want = bake(tf, p);
  std::mutex slot_mutex;
  std::shared_ptr<const BakedTables> slot;  // the last tables baked, dropped by the next thread
  std::vector<int> bad(3, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < 3; ++k)
    threads.emplace_back([&, k] {
      for (int i = 0; i < 4; ++i) {
        auto t = std::make_shared<const BakedTables>(bake(tf, p));
        if (!same_bits(t->full, want.full) || !same_bits(t->full_back, want.full_back) ||
            !same_bits(t->full_lit, want.full_lit))
          ++bad[size_t(k)];
        std::shared_ptr<const BakedTables> old;
        {
          std::lock_guard<std::mutex> lock(slot_mutex);
          old = std::exchange(slot, std::move(t));
        }
        old.reset();  // dropped here, on this thread, whoever baked it
      }
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(bad[size_t(k)], 0) << "thread " << k;
}

}  // namespace
}  // namespace tauview
