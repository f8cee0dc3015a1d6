#include "visibility.hpp"

#include <algorithm>
#include <cmath>

namespace autodrone::planner::detail {

Occupancy::Occupancy(const Grid& grid, bool allow_squeeze)
    : w_(grid.width()), h_(grid.height()), stride_(static_cast<std::size_t>(grid.width()) + 2), squeeze_(allow_squeeze) {
  cells_.assign(stride_ * (static_cast<std::size_t>(h_) + 2), 1);
  runs_.resize(static_cast<std::size_t>(h_));
  pinches_.resize(static_cast<std::size_t>(h_) + 1);
  refresh(grid, 0, h_ - 1);
}

void Occupancy::refresh(const Grid& grid, int y0, int y1) {
  y0 = std::max(0, y0);
  y1 = std::min(h_ - 1, y1);
  for (int y = y0; y <= y1; ++y)
    for (int x = 0; x < w_; ++x)
      cells_[static_cast<std::size_t>(y + 1) * stride_ + static_cast<std::size_t>(x + 1)] = grid.blocked(x, y) ? 1 : 0;
  for (int y = y0; y <= y1; ++y) rebuild_row(y);
  for (int Y = y0; Y <= y1 + 1; ++Y) rebuild_line(Y);
}

void Occupancy::rebuild_row(int row) {
  auto& runs = runs_[static_cast<std::size_t>(row)];
  runs.clear();
  int x = 0;
  while (x < w_) {
    while (x < w_ && blocked(x, row)) ++x;
    if (x == w_) break;
    int begin = x;
    while (x < w_ && !blocked(x, row)) ++x;
    runs.push_back({begin, x});
  }
}

void Occupancy::rebuild_line(int Y) {
  auto& p = pinches_[static_cast<std::size_t>(Y)];
  p.clear();
  for (int X = 1; X < w_; ++X)
    if (is_pinch(X, Y)) p.push_back(X);
}

bool Occupancy::point_free(Pt p) const { return point_in_free_cells(*this, p, squeeze_); }

bool segment_free(const Occupancy& occ, Pt a, Pt b) {
  if (!occ.point_free(a) || !occ.point_free(b)) return false;
  const double dx = b.x - a.x, dy = b.y - a.y;
  if (dx == 0 && dy == 0) return true;
  // Parameters t where the segment crosses grid lines, merged in order; each
  // open piece between two of them lies inside one cell or along one edge.
  auto crossings = [](double from, double d, std::vector<double>& out) {
    out.clear();
    if (d == 0) return;
    double lo = std::min(from, from + d), hi = std::max(from, from + d);
    for (double k = std::floor(lo) + 1; k < hi; k += 1) out.push_back((k - from) / d);
    if (d < 0) std::reverse(out.begin(), out.end());
  };
  thread_local std::vector<double> tx, ty, ts;
  crossings(a.x, dx, tx);
  crossings(a.y, dy, ty);
  ts.clear();
  ts.push_back(0);
  std::merge(tx.begin(), tx.end(), ty.begin(), ty.end(), std::back_inserter(ts));
  ts.push_back(1);
  const bool vertical_on_line = dx == 0 && a.x == std::floor(a.x);
  const bool horizontal_on_line = dy == 0 && a.y == std::floor(a.y);
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    if (ts[i + 1] <= ts[i]) continue;
    const double t = 0.5 * (ts[i] + ts[i + 1]);
    const double mx = a.x + t * dx, my = a.y + t * dy;
    const int cx = static_cast<int>(std::floor(mx)), cy = static_cast<int>(std::floor(my));
    if (vertical_on_line) {
      const int X = static_cast<int>(a.x);
      if (occ.blocked(X - 1, cy) && occ.blocked(X, cy)) return false;
    } else if (horizontal_on_line) {
      const int Y = static_cast<int>(a.y);
      if (occ.blocked(cx, Y - 1) && occ.blocked(cx, Y)) return false;
    } else if (occ.blocked(cx, cy)) {
      return false;
    }
  }
  if (!occ.allow_squeeze()) {
    // Lattice points on the segment must not be pinch points.
    for (double t : tx) {
      const double X = std::round(a.x + t * dx), Y = std::round(a.y + t * dy);
      if ((X - a.x) * dy - (Y - a.y) * dx == 0 && occ.is_pinch(static_cast<int>(X), static_cast<int>(Y))) return false;
    }
    if (dx == 0 && a.x == std::floor(a.x))
      for (double t : ty) {
        const double Y = std::round(a.y + t * dy);
        if (occ.is_pinch(static_cast<int>(a.x), static_cast<int>(Y))) return false;
      }
  }
  return true;
}

}  // namespace autodrone::planner::detail
