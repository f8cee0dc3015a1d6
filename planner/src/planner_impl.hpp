#pragma once
#include "autodrone/planner/planner.hpp"
#include "visibility.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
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
  virtual double warm_up() = 0;
  virtual const detail::Occupancy& occupancy() const = 0;
};

std::unique_ptr<PlannerImpl> make_fast_planner(const Grid& grid, bool allow_squeeze);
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
}  // namespace detail
}  // namespace autodrone::planner
