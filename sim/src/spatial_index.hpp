#pragma once
// The airborne drones by cell of a uniform grid, rebuilt every step (a
// counting sort), for the queries that would otherwise look at every pair.

#include "autodrone/planner/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace autodrone::sim {

using planner::Vec2;

class SpatialIndex {
 public:
  /// An index over a width_m x height_m m area in square cells of `cell` m (> 0).
  SpatialIndex(double width_m, double height_m, double cell = 50)
      : cell_(cell),
        cols_(static_cast<int>(std::ceil(width_m / cell)) + 1),
        rows_(static_cast<int>(std::ceil(height_m / cell)) + 1),
        start_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_) + 1, 0) {}  // empty until the first rebuild

  /// Indexes items 0..n-1 for which active(i) holds, at position(i) (m; outside the area: its border cell).
  template <class Active, class Position>
  void rebuild(std::size_t n, Active&& active, Position&& position) {
    const std::size_t cells = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
    start_.assign(cells + 1, 0);
    cell_of_.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i)
      if (active(i)) {
        const int k = cell_index(position(i));
        cell_of_[i] = k;
        ++start_[static_cast<std::size_t>(k) + 1];
      }
    for (std::size_t i = 0; i < cells; ++i) start_[i + 1] += start_[i];
    ids_.assign(static_cast<std::size_t>(start_[cells]), 0);
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t id = 0; id < n; ++id)
      if (cell_of_[id] >= 0) ids_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[id])]++)] = static_cast<int>(id);
  }

  /// Calls f(id) for the indexed items that may lie within r m of p (and some farther), in a stable order.
  template <class F>
  void for_each_near(const Vec2& p, double r, F&& f) const {
    const int x0 = cell_along(p.x() - r, cols_), x1 = cell_along(p.x() + r, cols_);
    const int y0 = cell_along(p.y() - r, rows_), y1 = cell_along(p.y() + r, rows_);
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) {
        const std::size_t k = static_cast<std::size_t>(cy * cols_ + cx);
        for (int i = start_[k]; i < start_[k + 1]; ++i) f(ids_[static_cast<std::size_t>(i)]);
      }
  }

 private:
  // The cell column (or row) of coordinate v (m), clamped to [0, n - 1] before
  // it becomes an int: a query's radius may be huge (a mover the size of
  // 1e127 m came from the fuzzer), and a double beyond int's range is
  // undefined behaviour to convert. NaN goes to 0.
  int cell_along(double v, int n) const {
    const double c = std::floor(v / cell_);
    if (!(c > 0)) return 0;
    return c >= n - 1 ? n - 1 : static_cast<int>(c);
  }
  int cell_index(const Vec2& p) const { return cell_along(p.y(), rows_) * cols_ + cell_along(p.x(), cols_); }

  double cell_;
  int cols_, rows_;
  std::vector<int> start_;    // per cell: first index into ids_
  std::vector<int> ids_;      // indexed items, grouped by cell
  std::vector<int> cell_of_;  // per item: its cell, or -1
};

}  // namespace autodrone::sim
