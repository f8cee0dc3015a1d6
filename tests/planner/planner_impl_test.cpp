// The engines' shared parts: the zeroed per-point arrays and the radix heap.
#include "planner_impl.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace dt = autodrone::planner::detail;

namespace {
struct Entry {
  double g;
  std::uint32_t parent, stamp;
};
using Array = dt::ZeroedArray<Entry>;
}  // namespace

TEST(ZeroedArray, EitherWayOfGettingPagesGivesZeroedWritableElements) {
  // Lazily from calloc or mapped in at once: n elements of zero bits, each
  // written and read back, and a reset (to fewer or more) zeroed again.
  for (Array::Pages pages : {Array::Pages::lazy, Array::Pages::mapped_in}) {
    Array a;
    EXPECT_EQ(a.size(), 0u);
    for (std::size_t n : {std::size_t{1}, std::size_t{6563}, std::size_t{70000}, std::size_t{300}}) {
      a.reset(n, pages);
      ASSERT_EQ(a.size(), n);
      for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(a[i].g == 0 && a[i].parent == 0 && a[i].stamp == 0) << i << " of " << n;
      for (std::size_t i = 0; i < n; ++i) a[i] = {double(i), std::uint32_t(i), 7};
      for (std::size_t i = 0; i < n; i += 97) ASSERT_EQ(a[i].parent, i);
      EXPECT_EQ(a[n - 1].stamp, 7u);
    }
    a.clear();
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].stamp, 0u);
    a.reset(0, pages);
    EXPECT_EQ(a.size(), 0u);
  }
}

TEST(RadixHeap, PopsInKeyOrderAndEqualKeysLastInFirstOut) {
  // Keys pushed never below the last popped (a consistent A*): pops come in
  // key order; among equal keys the last pushed first; top() is the least.
  // Twice on one heap, cleared between with items in it (a search that
  // reached D leaves some), as a planner's scratch heap is reused.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> step(0, 5);
  dt::RadixHeap h;
  for (int search = 0; search < 2; ++search) {
    h.clear();
    ASSERT_TRUE(h.empty());
    std::vector<std::pair<double, std::uint32_t>> pending;
    // The second search's keys start above all of the first's, as a later
    // query's may: nothing of the first may show through.
    double last = search * 1e4;
    std::uint32_t id = 0;
    for (int round = 0; round < 2000; ++round) {
      for (int k = 0; k < 3; ++k) {
        const double key = last + (rng() % 4 == 0 ? 0.0 : step(rng));
        h.push(key, id);
        pending.emplace_back(key, id++);
      }
      // What must come out: the least key, the latest pushed among its equals.
      auto best = pending.begin();
      for (auto it = pending.begin(); it != pending.end(); ++it)
        if (it->first < best->first || (it->first == best->first && it->second > best->second)) best = it;
      ASSERT_EQ(h.top(), best->first) << "search " << search << " round " << round;
      const auto [key, got] = h.pop();
      ASSERT_EQ(got, best->second) << "search " << search << " round " << round;
      ASSERT_EQ(key, best->first);
      last = key;
      pending.erase(best);
    }
  }
  while (!h.empty()) h.pop();
  EXPECT_TRUE(h.empty());
}
