#pragma once
// Sorting short arrays of 64-bit keys without data-dependent branches.
//
// A warm-up sorts one short list of edges per corner and half-plane (on a
// random 10 % 512 x 512 map 151 000 sorts of 18 keys on average, all of at
// most 64). std::sort sorts such lists mostly by insertion sort, whose branches
// are coin tosses: 29 mispredicted branches a sort, a fifth of the warm-up's. A
// sorting network compares fixed pairs of places whatever the keys, each pair
// by a compare and two conditional moves.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

namespace autodrone::planner::detail {

/// Places compared and exchanged by a sorting network: the smaller key goes
/// to `lo`, the larger to `hi` (lo < hi).
struct CompareExchange {
  std::uint8_t lo, hi;
};

namespace sorting_networks {

/// The most keys a network here sorts.
inline constexpr std::size_t kMax = 64;

/// Calls f(lo, hi) for each exchange of Batcher's odd-even merge sort for n
/// keys, in order: the network of the next power of two, without the
/// exchanges that touch a place >= n. (Those places would hold keys larger
/// than any other, which no exchange moves: the network sorts n keys as it
/// sorts them padded.)
template <class F>
constexpr void for_each_exchange(std::size_t n, F f) {
  std::size_t N = 1;
  while (N < n) N <<= 1;
  for (std::size_t p = 1; p < N; p <<= 1)
    for (std::size_t k = p; k >= 1; k >>= 1)
      for (std::size_t j = k % p; j + k < N; j += 2 * k)
        for (std::size_t i = 0; i < std::min(k, N - j - k); ++i)
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p) && i + j + k < n) f(i + j, i + j + k);
}

constexpr std::size_t count_exchanges() {
  std::size_t c = 0;
  for (std::size_t n = 0; n <= kMax; ++n) for_each_exchange(n, [&](std::size_t, std::size_t) { ++c; });
  return c;
}

/// Every network's exchanges, n = 0 to kMax one after the other; network n
/// is [pairs + first[n], pairs + first[n + 1]).
struct Tables {
  std::array<CompareExchange, count_exchanges()> pairs{};
  std::array<std::uint32_t, kMax + 2> first{};
};

constexpr Tables build_tables() {
  Tables t;
  std::size_t c = 0;
  for (std::size_t n = 0; n <= kMax; ++n) {
    t.first[n] = static_cast<std::uint32_t>(c);
    for_each_exchange(n, [&](std::size_t lo, std::size_t hi) {
      t.pairs[c++] = {static_cast<std::uint8_t>(lo), static_cast<std::uint8_t>(hi)};
    });
  }
  t.first[kMax + 1] = static_cast<std::uint32_t>(c);
  return t;
}

inline constexpr Tables kTables = build_tables();

}  // namespace sorting_networks

/// Sorts [first, last) ascending: by a sorting network for up to
/// sorting_networks::kMax keys, by std::sort beyond. The result is the same
/// either way (keys are totally ordered), so only the branches differ.
inline void sort_keys(std::uint64_t* first, std::uint64_t* last) {
  const auto n = static_cast<std::size_t>(last - first);
  if (n > sorting_networks::kMax) {
    std::sort(first, last);
    return;
  }
  const auto& t = sorting_networks::kTables;
  for (const CompareExchange* e = t.pairs.data() + t.first[n]; e != t.pairs.data() + t.first[n + 1]; ++e) {
    const std::uint64_t a = first[e->lo], b = first[e->hi];
    first[e->lo] = a < b ? a : b;
    first[e->hi] = a < b ? b : a;
  }
}

}  // namespace autodrone::planner::detail
