#pragma once
#include "autodrone/planner/planner.hpp"
#include "visibility.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#if defined(__linux__)
#include <sys/mman.h>
#endif
#include <type_traits>
#include <vector>

namespace autodrone::planner {

/// A method's engine. Works in cell units on the (inflated) search grid.
class PlannerImpl {
 public:
  virtual ~PlannerImpl() = default;
  /// Plans between valid points in cell units; fills status, waypoints (cell
  /// units), counts. The facade validates endpoints and converts units.
  virtual void plan(detail::Pt from, detail::Pt to, PlanResult& out) = 0;
  /// Occupancy of rows [y0, y1] changed in `grid` (already applied).
  virtual void changed(const Grid& grid, int x0, int y0, int x1, int y1) = 0;
  /// Builds everything built lazily; returns microseconds.
  virtual double warm_up(unsigned threads) = 0;
  virtual const detail::Occupancy& occupancy() const = 0;
  virtual PlannerStats stats() const = 0;
};

std::unique_ptr<PlannerImpl> make_fast_planner(const Grid& grid, bool allow_squeeze, int landmarks);
std::unique_ptr<PlannerImpl> make_paper_planner(const Grid& grid, bool allow_squeeze);

namespace detail {
inline double elapsed_us(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - since).count();
}
// sqrt, not hypot: hypot is several times slower and overflow cannot happen here.
inline double dist(Pt a, Pt b) { return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)); }

/// 4-ary min-heap of (key, id) with lazy deletion; storage kept between
/// queries. Ordered by key alone (ties in the heap's own, deterministic
/// order). Four children per node: half the levels of a binary heap, and the
/// four sit in one cache line.
struct MinHeap {
  struct Item {
    double first;
    std::uint32_t second;
  };
  std::vector<Item> items;
  void clear() { items.clear(); }
  bool empty() const { return items.empty(); }
  void push(double key, std::uint32_t id) {
    std::size_t i = items.size();
    items.push_back({key, id});
    Item* a = items.data();
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!(key < a[parent].first)) break;
      a[i] = a[parent];
      i = parent;
    }
    a[i] = {key, id};
  }
  /// Removes and returns the least key (the heap must not be empty).
  std::pair<double, std::uint32_t> pop() {
    Item* a = items.data();
    const Item top = a[0], last = items.back();
    items.pop_back();
    const std::size_t n = items.size();
    if (n > 0) {
      std::size_t i = 0;
      for (;;) {
        const std::size_t first = 4 * i + 1;
        if (first >= n) break;
        std::size_t best = first;
        for (std::size_t k = first + 1; k < std::min(first + 4, n); ++k)
          if (a[k].first < a[best].first) best = k;
        if (!(a[best].first < last.first)) break;
        a[i] = a[best];
        i = best;
      }
      a[i] = last;
    }
    return {top.first, top.second};
  }
};

/// An array of n elements that start as all-zero bits, from calloc: the
/// system hands out large zeroed blocks lazily, so creating one touches none
/// of its pages, and its users only the pages they reach. (Value-initialised
/// arrays per lattice point were most of a large map's build: a 1024 x 1024
/// map's three came to 6 MB, some 1 500 page faults.) For element types
/// whose all-zero bits are a valid value.
///
/// Or, with Pages::mapped_in, from the system at once with every page mapped
/// (Linux: an anonymous mapping with MAP_POPULATE), for an array its users
/// will touch nearly all of: one call maps them all, where touching them maps
/// one page per fault, and a page first read and then written costs two (the
/// shared zero page, then its copy). On this VM a fault cost 3.7-4.2 us, a
/// read then a write 5.4-6.7 us, and a page mapped in at once 2.2-3.3 us
/// (2026-12-24).
template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  enum class Pages { lazy, mapped_in };
  ZeroedArray() = default;
  ZeroedArray(const ZeroedArray&) = delete;
  ZeroedArray& operator=(const ZeroedArray&) = delete;
  ~ZeroedArray() { release(); }
  /// n zeroed elements in place of the old ones (thrown std::bad_alloc if not).
  void reset(std::size_t n, Pages pages = Pages::lazy) {
    release();
    if (n == 0) return;
#if defined(__linux__)
    if (pages == Pages::mapped_in) {
      const std::size_t bytes = n * sizeof(T);
      void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      p_ = static_cast<T*>(p);
      n_ = n;
      mapped_bytes_ = bytes;
      return;
    }
#else
    (void)pages;
#endif
    p_ = static_cast<T*>(std::calloc(n, sizeof(T)));
    if (!p_) throw std::bad_alloc();
    n_ = n;
  }
  /// Every element back to zero bits (touches every page).
  void clear() { std::fill(p_, p_ + n_, T{}); }
  std::size_t size() const { return n_; }
  T& operator[](std::size_t i) { return p_[i]; }
  const T& operator[](std::size_t i) const { return p_[i]; }

 private:
  void release() {
#if defined(__linux__)
    if (mapped_bytes_) munmap(p_, mapped_bytes_);
    else std::free(p_);
#else
    std::free(p_);
#endif
    p_ = nullptr;
    n_ = 0;
    mapped_bytes_ = 0;
  }
  T* p_ = nullptr;
  std::size_t n_ = 0;
  std::size_t mapped_bytes_ = 0;  // from mmap (Pages::mapped_in), else 0: from calloc
};

/// Radix heap of (key, id) for a search whose keys never fall below the last
/// key popped (A* with a consistent heuristic): a push is an append, and an
/// item moves between buckets at most a few times before it is popped. Keys
/// are non-negative doubles, whose bit patterns order like the numbers; a key
/// pushed below the last pop (by a rounding, never by more) counts as equal to
/// it. Items of equal key pop last in, first out: deterministic.
class RadixHeap {
 public:
  struct Item {
    double key;
    std::uint32_t id;
  };
  void clear() {
    for (std::uint64_t m = used_; m; m &= m - 1) {
      const auto b = static_cast<std::size_t>(std::countr_zero(m));
      buckets_[b].clear();
      min_[b] = kEmpty;
    }
    used_ = 0;
    last_ = 0;
    last_bits_ = 0;
  }
  bool empty() const { return used_ == 0; }
  void push(double key, std::uint32_t id) {
    if (!(key > last_)) key = last_;
    const std::size_t b = bucket_of(bits(key));
    lower_min(b, key);
    buckets_[b].push_back({key, id});
  }
  /// The least key (the heap must not be empty).
  double top() const { return min_[static_cast<std::size_t>(std::countr_zero(used_))]; }
  /// Removes and returns an item of least key (the heap must not be empty).
  Item pop() {
    if (!(used_ & 1)) {
      // The least key becomes the reference, and the items of its bucket
      // spread into lower buckets by their first bit that differs from it.
      const std::size_t i = static_cast<std::size_t>(std::countr_zero(used_));
      last_ = min_[i];
      last_bits_ = bits(last_);
      used_ &= ~(std::uint64_t{1} << i);
      min_[i] = kEmpty;
      std::vector<Item>& from = buckets_[i];
      for (const Item& it : from) {
        const std::size_t b = bucket_of(bits(it.key));
        lower_min(b, it.key);
        buckets_[b].push_back(it);
      }
      from.clear();
    }
    std::vector<Item>& zero = buckets_[0];
    const Item it = zero.back();
    zero.pop_back();
    if (zero.empty()) {
      used_ &= ~std::uint64_t{1};
      min_[0] = kEmpty;
    }
    return it;
  }
 private:
  static std::uint64_t bits(double k) { return std::bit_cast<std::uint64_t>(k); }
  // The bucket of a key's bits: 0 for last_'s own (countl_zero(0) is 64).
  // Here and in lower_min, selects rather than branches: whether a key
  // lowers its bucket's least is a coin toss (a fifth of a warm query's
  // mispredicted branches on random512-20-0 were the heap's).
  std::size_t bucket_of(std::uint64_t b) const { return static_cast<std::size_t>(64 - std::countl_zero(b ^ last_bits_)); }
  // Bucket b holds a key `key` from now on: its least key, and its bit.
  // (An empty bucket's least is +infinity, so this is a minsd.)
  void lower_min(std::size_t b, double key) {
    min_[b] = std::min(min_[b], key);
    used_ |= std::uint64_t{1} << b;
  }
  static constexpr double kEmpty = std::numeric_limits<double>::infinity();
  std::array<std::vector<Item>, 65> buckets_;
  std::array<double, 65> min_ = filled(kEmpty);  // per bucket, kEmpty while it is empty
  static constexpr std::array<double, 65> filled(double v) {
    std::array<double, 65> a{};
    a.fill(v);
    return a;
  }
  std::uint64_t used_ = 0;  // bit b: bucket b holds items (buckets 0..63; 64 never occurs for keys >= 0)
  double last_ = 0;
  std::uint64_t last_bits_ = 0;
};
}  // namespace detail
}  // namespace autodrone::planner
