#pragma once
#include "autodrone/planner/planner.hpp"
#include "visibility.hpp"

#include <chrono>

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

/// Binary min-heap of (key, id) with lazy deletion; storage kept between queries.
/// Ordered by key alone (ties in the heap's own, deterministic order).
struct MinHeap {
  std::vector<std::pair<double, std::uint32_t>> items;
  static bool later(const std::pair<double, std::uint32_t>& a, const std::pair<double, std::uint32_t>& b) { return a.first > b.first; }
  void clear() { items.clear(); }
  bool empty() const { return items.empty(); }
  void push(double key, std::uint32_t id) {
    items.emplace_back(key, id);
    std::push_heap(items.begin(), items.end(), later);
  }
  std::pair<double, std::uint32_t> pop() {
    std::pop_heap(items.begin(), items.end(), later);
    auto top = items.back();
    items.pop_back();
    return top;
  }
};
}  // namespace detail
}  // namespace autodrone::planner
