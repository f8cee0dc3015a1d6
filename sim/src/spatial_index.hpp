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
    const int x0 = std::max(0, static_cast<int>(std::floor((p.x() - r) / cell_))), x1 = std::min(cols_ - 1, static_cast<int>(std::floor((p.x() + r) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((p.y() - r) / cell_))), y1 = std::min(rows_ - 1, static_cast<int>(std::floor((p.y() + r) / cell_)));
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) {
        const std::size_t k = static_cast<std::size_t>(cy * cols_ + cx);
        for (int i = start_[k]; i < start_[k + 1]; ++i) f(ids_[static_cast<std::size_t>(i)]);
      }
  }

 private:
  int cell_index(const Vec2& p) const {
    const int cx = std::clamp(static_cast<int>(std::floor(p.x() / cell_)), 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(std::floor(p.y() / cell_)), 0, rows_ - 1);
    return cy * cols_ + cx;
  }

  double cell_;
  int cols_, rows_;
  std::vector<int> start_;    // per cell: first index into ids_
  std::vector<int> ids_;      // indexed items, grouped by cell
  std::vector<int> cell_of_;  // per item: its cell, or -1
};

}  // namespace autodrone::sim
