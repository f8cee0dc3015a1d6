// Row-by-row visibility scan (template body of scan_visible).
//
// The rays from the root going up (or down) are kept as a set of closed or
// half-open cones of slopes u = dx/|dy|. Crossing the strip of one cell row, a
// ray from (a, y_lo) to (b, y_hi) stays free iff its x-range lies within the
// closed extent of one run of free cells; that cuts each cone into at most one
// child per run. Nodes on the strip's far line inside a child cone are visible.
// Horizontal rays along a grid line are walked separately.
#pragma once

#include <algorithm>
#include <cmath>

namespace autodrone::planner::detail {

struct Slope {  // n / d with d >= 0; d == 0 means +-infinity by the sign of n
  double n = 0;
  double d = 1;
};
inline bool slope_less(Slope a, Slope b) { return a.n * b.d < b.n * a.d; }
inline bool slope_equal(Slope a, Slope b) { return a.n * b.d == b.n * a.d; }

struct Cone {
  Slope lo{-1, 0}, hi{1, 0};
  bool lo_open = true, hi_open = true;
};

inline bool cone_contains(const Cone& c, Slope s) {
  if (slope_less(s, c.lo) || slope_less(c.hi, s)) return false;
  if (c.lo_open && slope_equal(s, c.lo)) return false;
  if (c.hi_open && slope_equal(s, c.hi)) return false;
  return true;
}

template <class Visit>
void scan_half(const Occupancy& occ, const LineNodes& nodes, Pt r, int dir, const Cone& start, Visit& visit, ScanBox& box,
               std::vector<Cone>& cones, std::vector<Cone>& next) {
  const int H = occ.height();
  cones.clear();
  cones.push_back(start);
  int j = dir > 0 ? static_cast<int>(std::floor(r.y)) : static_cast<int>(std::ceil(r.y)) - 1;
  while (!cones.empty() && j >= 0 && j < H) {
    const double ylo = dir > 0 ? std::max(r.y, static_cast<double>(j)) : std::min(r.y, static_cast<double>(j + 1));
    const double yhi = dir > 0 ? j + 1.0 : static_cast<double>(j);
    const double h0 = std::abs(ylo - r.y), h1 = std::abs(yhi - r.y);
    next.clear();
    const auto runs = occ.runs(j);
    // Every cell a cone looks at, blocked or not, is part of the scanned region.
    box.y0 = std::min(box.y0, j);
    box.y1 = std::max(box.y1, j + 1);
    for (const Cone& c : cones) {
      // x-range the cone covers in this strip (loose; the exact test follows).
      double xmin = -1, xmax = occ.width() + 1.0;
      if (c.lo.d > 0) { double u = c.lo.n / c.lo.d; xmin = r.x + std::min(u * h0, u * h1) - 1e-7; }
      if (c.hi.d > 0) { double u = c.hi.n / c.hi.d; xmax = r.x + std::max(u * h0, u * h1) + 1e-7; }
      box.x0 = std::min(box.x0, static_cast<int>(std::floor(std::max(-1.0, xmin))) - 1);
      box.x1 = std::max(box.x1, static_cast<int>(std::ceil(std::min(occ.width() + 1.0, xmax))) + 1);
      auto it = std::lower_bound(runs.begin(), runs.end(), xmin,
                                 [](const Run& run, double x) { return run.end < x; });
      for (; it != runs.end() && it->begin <= xmax; ++it) {
        if (h0 == 0 && !(it->begin <= r.x && r.x <= it->end)) continue;
        Cone k = c;
        auto raise_lo = [&](Slope s) {
          if (slope_less(k.lo, s)) { k.lo = s; k.lo_open = false; }
        };
        auto lower_hi = [&](Slope s) {
          if (slope_less(s, k.hi)) { k.hi = s; k.hi_open = false; }
        };
        raise_lo({it->begin - r.x, h1});
        lower_hi({it->end - r.x, h1});
        if (h0 > 0) {
          raise_lo({it->begin - r.x, h0});
          lower_hi({it->end - r.x, h0});
        }
        bool nonempty = slope_less(k.lo, k.hi) || (slope_equal(k.lo, k.hi) && !k.lo_open && !k.hi_open);
        if (nonempty) next.push_back(k);
      }
    }
    // Nodes on the far line of the strip.
    const int Y = static_cast<int>(yhi);
    const auto& line = nodes.lines[static_cast<std::size_t>(Y)];
    for (const Cone& k : next) {
      double xa = r.x + k.lo.n / k.lo.d * h1, xb = r.x + k.hi.n / k.hi.d * h1;
      auto it = std::lower_bound(line.begin(), line.end(), xa - 1e-7,
                                 [](const std::pair<int, std::uint32_t>& n, double x) { return n.first < x; });
      for (; it != line.end() && it->first <= xb + 1e-7; ++it)
        if (cone_contains(k, {it->first - r.x, h1}) && (occ.allow_squeeze() || !occ.is_pinch(it->first, Y)))
          visit(it->second, it->first, Y);
    }
    if (!occ.allow_squeeze() && !next.empty()) {
      // Without the squeeze a pinch point is an obstacle: cut its ray out.
      const auto pinches = occ.pinches_on_line(Y);
      if (!pinches.empty()) {
        cones.clear();
        for (Cone k : next) {
          double xa = r.x + k.lo.n / k.lo.d * h1, xb = r.x + k.hi.n / k.hi.d * h1;
          auto it = std::lower_bound(pinches.begin(), pinches.end(), xa - 1e-7,
                                     [](int px, double x) { return px < x; });
          for (; it != pinches.end() && *it <= xb + 1e-7; ++it) {
            Slope s{*it - r.x, h1};
            if (!cone_contains(k, s)) continue;
            Cone left = k;
            left.hi = s; left.hi_open = true;
            if (slope_less(left.lo, left.hi)) cones.push_back(left);
            k.lo = s; k.lo_open = true;
          }
          if (slope_less(k.lo, k.hi) || (slope_equal(k.lo, k.hi) && !k.lo_open && !k.hi_open)) cones.push_back(k);
        }
        j += dir;
        continue;
      }
    }
    std::swap(cones, next);
    j += dir;
  }
}

template <class Visit>
void scan_horizontal(const Occupancy& occ, const LineNodes& nodes, Pt r, int dir, Visit& visit, ScanBox& box) {
  const int Y = static_cast<int>(r.y);
  const auto& line = nodes.lines[static_cast<std::size_t>(Y)];
  // Walk unit pieces of the line y = Y from the root; a piece is passable if a
  // cell on either side of it is free.
  int c = dir > 0 ? static_cast<int>(std::floor(r.x)) : static_cast<int>(std::ceil(r.x)) - 1;
  box.y0 = std::min(box.y0, Y - 1);
  box.y1 = std::max(box.y1, Y + 1);
  // Nodes ahead of the root on this line, nearest first.
  auto fwd = std::upper_bound(line.begin(), line.end(), r.x, [](double x, const std::pair<int, std::uint32_t>& n) { return x < n.first; });
  auto back = std::make_reverse_iterator(std::lower_bound(line.begin(), line.end(), r.x,
                                                          [](const std::pair<int, std::uint32_t>& n, double x) { return n.first < x; }));
  while (c >= 0 && c < occ.width()) {
    box.x0 = std::min(box.x0, c - 1);
    box.x1 = std::max(box.x1, c + 2);
    if (occ.blocked(c, Y - 1) && occ.blocked(c, Y)) break;
    const int X = dir > 0 ? c + 1 : c;  // lattice point at the end of this piece
    if (!occ.allow_squeeze() && occ.is_pinch(X, Y)) break;
    if (dir > 0) {
      if (fwd != line.end() && fwd->first == X) visit(fwd->second, X, Y), ++fwd;
    } else {
      if (back != line.rend() && back->first == X) visit(back->second, X, Y), ++back;
    }
    c += dir;
  }
}

template <class Visit>
ScanBox scan_visible(const Occupancy& occ, const LineNodes& nodes, Pt root, Visit&& visit) {
  thread_local std::vector<Cone> cones, next;
  ScanBox box{static_cast<int>(std::floor(root.x)) - 1, static_cast<int>(std::floor(root.y)) - 1,
              static_cast<int>(std::ceil(root.x)) + 1, static_cast<int>(std::ceil(root.y)) + 1};
  scan_half(occ, nodes, root, +1, Cone{}, visit, box, cones, next);
  scan_half(occ, nodes, root, -1, Cone{}, visit, box, cones, next);
  if (root.y == std::floor(root.y)) {
    scan_horizontal(occ, nodes, root, +1, visit, box);
    scan_horizontal(occ, nodes, root, -1, visit, box);
  }
  return box;
}

template <class Visit>
void scan_wedge(const Occupancy& occ, const LineNodes& nodes, Pt root, Pt from, Pt to, Visit&& visit) {
  thread_local std::vector<Cone> cones, next;
  ScanBox box{};
  auto in_wedge = [&](double x, double y) {
    const double c1 = from.x * y - from.y * x, c2 = x * to.y - y * to.x;
    if (c1 < 0 || c2 < 0) return false;
    // Collinear with an edge counts only in that edge's direction, not opposite it.
    if (c1 == 0 && from.x * x + from.y * y < 0) return false;
    if (c2 == 0 && to.x * x + to.y * y < 0) return false;
    return true;
  };
  // Upper half: slope u = dx/dy falls as the angle grows, so `from` bounds it above.
  if (from.y > 0 || to.y > 0 || in_wedge(0, 1)) {
    Cone c;
    if (from.y > 0) { c.hi = {from.x, from.y}; c.hi_open = false; }
    if (to.y > 0) { c.lo = {to.x, to.y}; c.lo_open = false; }
    scan_half(occ, nodes, root, +1, c, visit, box, cones, next);
  }
  // Lower half: slope u = dx/|dy| grows with the angle, so `from` bounds it below.
  if (from.y < 0 || to.y < 0 || in_wedge(0, -1)) {
    Cone c;
    if (from.y < 0) { c.lo = {from.x, -from.y}; c.lo_open = false; }
    if (to.y < 0) { c.hi = {to.x, -to.y}; c.hi_open = false; }
    scan_half(occ, nodes, root, -1, c, visit, box, cones, next);
  }
  if (root.y == std::floor(root.y)) {
    if (in_wedge(1, 0)) scan_horizontal(occ, nodes, root, +1, visit, box);
    if (in_wedge(-1, 0)) scan_horizontal(occ, nodes, root, -1, visit, box);
  }
}

}  // namespace autodrone::planner::detail
