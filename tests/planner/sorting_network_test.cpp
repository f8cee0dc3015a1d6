#include "sorting_network.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <vector>

namespace dt = autodrone::planner::detail;

// By the 0-1 principle a network sorts every input if it sorts every input of
// zeros and ones: all of them for up to 16 keys.
TEST(SortingNetwork, SortsEveryInputOfZerosAndOnesUpTo16Keys) {
  for (std::size_t n = 0; n <= 16; ++n)
    for (std::uint32_t bits = 0; bits < (1u << n); ++bits) {
      std::vector<std::uint64_t> keys(n);
      for (std::size_t i = 0; i < n; ++i) keys[i] = (bits >> i) & 1u;
      dt::sort_keys(keys.data(), keys.data() + n);
      ASSERT_TRUE(std::is_sorted(keys.begin(), keys.end())) << n << " keys, bits " << bits;
      ASSERT_EQ(std::count(keys.begin(), keys.end(), 1u), std::popcount(bits)) << n << " keys, bits " << bits;
    }
}

// Up to the networks' limit and past it (std::sort there): the same order as
// std::sort, on keys with repeats and on keys already sorted or reversed.
TEST(SortingNetwork, SortsAsStdSortDoesForAnyLength) {
  std::mt19937_64 rng(3);
  for (std::size_t n = 0; n <= dt::sorting_networks::kMax + 16; ++n)
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<std::uint64_t> keys(n);
      const std::uint64_t range = trial % 3 == 0 ? 4 : ~std::uint64_t{0};
      for (auto& k : keys) k = rng() % range;
      if (trial == 1) std::sort(keys.begin(), keys.end());
      if (trial == 2) std::sort(keys.rbegin(), keys.rend());
      std::vector<std::uint64_t> want = keys;
      std::sort(want.begin(), want.end());
      dt::sort_keys(keys.data(), keys.data() + n);
      ASSERT_EQ(keys, want) << n << " keys, trial " << trial;
    }
}

// Each network has no more exchanges than Batcher's for the next power of
// two (19, 63, 191 and 543 for 8, 16, 32 and 64 keys), and every exchange
// stays inside the keys it sorts.
TEST(SortingNetwork, NetworksAreBatchersCutToLength) {
  const auto& t = dt::sorting_networks::kTables;
  auto size = [&](std::size_t n) { return t.first[n + 1] - t.first[n]; };
  EXPECT_EQ(size(8), 19u);
  EXPECT_EQ(size(16), 63u);
  EXPECT_EQ(size(32), 191u);
  EXPECT_EQ(size(64), 543u);
  for (std::size_t n = 0; n <= dt::sorting_networks::kMax; ++n)
    for (std::uint32_t e = t.first[n]; e < t.first[n + 1]; ++e) {
      ASSERT_LT(t.pairs[e].lo, t.pairs[e].hi);
      ASSERT_LT(t.pairs[e].hi, n);
    }
}
