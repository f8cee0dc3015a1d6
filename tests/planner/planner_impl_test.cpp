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
  // key order; among equal keys the last pushed first.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> step(0, 5);
  dt::RadixHeap h;
  std::vector<std::pair<double, std::uint32_t>> pending;
  double last = 0;
  std::uint32_t id = 0;
  for (int round = 0; round < 2000; ++round) {
    for (int k = 0; k < 3; ++k) {
      const double key = last + (rng() % 4 == 0 ? 0.0 : step(rng));
      h.push(key, id);
      pending.emplace_back(key, id++);
    }
    const auto [key, got] = h.pop();
    // What must come out: the least key, the latest pushed among its equals.
    auto best = pending.begin();
    for (auto it = pending.begin(); it != pending.end(); ++it)
      if (it->first < best->first || (it->first == best->first && it->second > best->second)) best = it;
    ASSERT_EQ(got, best->second) << "round " << round;
    ASSERT_EQ(key, best->first);
    last = key;
    pending.erase(best);
  }
  while (!h.empty()) h.pop();
  EXPECT_TRUE(h.empty());
}
