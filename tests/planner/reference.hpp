#pragma once
// An independent brute-force reference for the planner tests: visibility by
// exact segment-against-cell tests (every blocked cell's open square, every edge
// shared by two blocked cells, every pinch point), over every candidate point,
// then a dense Dijkstra. Slow on purpose; only for small maps.
#include "autodrone/planner/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace reference {

using autodrone::planner::Grid;
using autodrone::planner::Vec2;

/// A w x h grid of 1 m cells, each blocked with probability `density`.
inline Grid random_grid(std::mt19937_64& rng, int w, int h, double density) {
  Grid g(w, h, 1.0);
  std::bernoulli_distribution blocked(density);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (blocked(rng)) g.set(x, y, true);
  return g;
}

struct Map {
  int w = 0, h = 0;
  std::vector<char> cells;  // 1 = blocked
  bool blocked(int x, int y) const { return x < 0 || y < 0 || x >= w || y >= h || cells[y * w + x]; }
  static Map from(const Grid& g) {
    Map m{g.width(), g.height(), {}};
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) m.cells.push_back(g.blocked(x, y) ? 1 : 0);
    return m;
  }
  bool pinch(int X, int Y) const {
    bool a = blocked(X, Y), b = blocked(X - 1, Y), c = blocked(X - 1, Y - 1), d = blocked(X, Y - 1);
    return (a && c && !b && !d) || (b && d && !a && !c);
  }
};

// Does the segment a-b meet the open square (x, x+1) x (y, y+1)?
inline bool meets_open_cell(Vec2 a, Vec2 b, int x, int y) {
  double t0 = 0, t1 = 1;
  const double lo[2] = {double(x), double(y)}, hi[2] = {x + 1.0, y + 1.0};
  for (int k = 0; k < 2; ++k) {
    const double p = a[k], d = b[k] - a[k];
    if (d == 0) {
      if (!(p > lo[k] && p < hi[k])) return false;
      continue;
    }
    double ta = (lo[k] - p) / d, tb = (hi[k] - p) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

inline bool point_free(const Map& m, Vec2 p, bool squeeze) {
  if (!(p.x() >= 0 && p.y() >= 0 && p.x() <= m.w && p.y() <= m.h)) return false;
  // Free if some closed free cell contains it.
  for (int y = int(std::floor(p.y())) - 1; y <= int(std::floor(p.y())); ++y)
    for (int x = int(std::floor(p.x())) - 1; x <= int(std::floor(p.x())); ++x)
      if (!m.blocked(x, y) && p.x() >= x && p.x() <= x + 1 && p.y() >= y && p.y() <= y + 1) {
        if (!squeeze && p.x() == std::floor(p.x()) && p.y() == std::floor(p.y()) && m.pinch(int(p.x()), int(p.y()))) return false;
        return true;
      }
  return false;
}

inline bool segment_free(const Map& m, Vec2 a, Vec2 b, bool squeeze) {
  if (!point_free(m, a, squeeze) || !point_free(m, b, squeeze)) return false;
  const int x0 = int(std::floor(std::min(a.x(), b.x()))) - 1, x1 = int(std::floor(std::max(a.x(), b.x()))) + 1;
  const int y0 = int(std::floor(std::min(a.y(), b.y()))) - 1, y1 = int(std::floor(std::max(a.y(), b.y()))) + 1;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (m.blocked(x, y) && x >= 0 && y >= 0 && x < m.w && y < m.h && meets_open_cell(a, b, x, y)) return false;
  // Edges shared by two blocked cells (outside counts as blocked), overlapped with positive length.
  if (a.x() == b.x() && a.x() == std::floor(a.x())) {
    const int X = int(a.x());
    const double lo = std::min(a.y(), b.y()), hi = std::max(a.y(), b.y());
    for (int y = y0; y <= y1; ++y)
      if (m.blocked(X - 1, y) && m.blocked(X, y) && std::min(hi, y + 1.0) > std::max(lo, double(y))) return false;
  }
  if (a.y() == b.y() && a.y() == std::floor(a.y())) {
    const int Y = int(a.y());
    const double lo = std::min(a.x(), b.x()), hi = std::max(a.x(), b.x());
    for (int x = x0; x <= x1; ++x)
      if (m.blocked(x, Y - 1) && m.blocked(x, Y) && std::min(hi, x + 1.0) > std::max(lo, double(x))) return false;
  }
  if (!squeeze)
    for (int Y = std::max(0, y0); Y <= std::min(m.h, y1 + 1); ++Y)
      for (int X = std::max(0, x0); X <= std::min(m.w, x1 + 1); ++X) {
        if (!m.pinch(X, Y)) continue;
        const double cr = (b.x() - a.x()) * (Y - a.y()) - (b.y() - a.y()) * (X - a.x());
        if (cr == 0 && X >= std::min(a.x(), b.x()) && X <= std::max(a.x(), b.x()) && Y >= std::min(a.y(), b.y()) &&
            Y <= std::max(a.y(), b.y()))
          return false;
      }
  return true;
}

/// Candidate bend points: every lattice point of a small map, or the corners of
/// blocked cells on a larger one (a taut path bends only at such corners).
inline std::vector<Vec2> candidates(const Map& m) {
  std::vector<Vec2> out;
  const bool all = m.w <= 14 && m.h <= 14;
  for (int Y = 0; Y <= m.h; ++Y)
    for (int X = 0; X <= m.w; ++X) {
      bool corner = false;
      for (int dy = -1; dy <= 0; ++dy)
        for (int dx = -1; dx <= 0; ++dx) {
          int x = X + dx, y = Y + dy;
          if (x >= 0 && y >= 0 && x < m.w && y < m.h && m.cells[y * m.w + x]) corner = true;
        }
      if (all || corner) out.emplace_back(X, Y);
    }
  return out;
}

/// All-pairs visibility among the candidates, built once per map and mode.
struct Graph {
  Map map;
  bool squeeze = true;
  std::vector<Vec2> pts;
  std::vector<std::vector<double>> w;  // < 0 = not visible
  Graph(const Map& m, bool sq) : map(m), squeeze(sq), pts(candidates(m)) {
    const std::size_t n = pts.size();
    w.assign(n, std::vector<double>(n, -1));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (segment_free(map, pts[i], pts[j], squeeze)) w[i][j] = w[j][i] = (pts[i] - pts[j]).norm();
  }
  /// Shortest length, or -1 if unreachable, or -2 if an endpoint is invalid. Cell units.
  double shortest(Vec2 s, Vec2 d) const {
    if (!point_free(map, s, squeeze) || !point_free(map, d, squeeze)) return -2;
    if (segment_free(map, s, d, squeeze)) return (s - d).norm();
    const std::size_t n = pts.size();
    std::vector<double> g(n, std::numeric_limits<double>::infinity()), to_d(n, -1);
    std::vector<char> done(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (segment_free(map, s, pts[i], squeeze)) g[i] = (s - pts[i]).norm();
      if (segment_free(map, pts[i], d, squeeze)) to_d[i] = (pts[i] - d).norm();
    }
    double best = std::numeric_limits<double>::infinity();
    for (;;) {
      std::size_t u = n;
      for (std::size_t i = 0; i < n; ++i)
        if (!done[i] && std::isfinite(g[i]) && (u == n || g[i] < g[u])) u = i;
      if (u == n || g[u] >= best) break;
      done[u] = 1;
      if (to_d[u] >= 0) best = std::min(best, g[u] + to_d[u]);
      for (std::size_t v = 0; v < n; ++v)
        if (!done[v] && w[u][v] >= 0 && g[u] + w[u][v] < g[v]) g[v] = g[u] + w[u][v];
    }
    return std::isfinite(best) ? best : -1;
  }
};

/// Distance from segment a-b to the closed square of cell (x, y).
inline double segment_cell_distance(Vec2 a, Vec2 b, int x, int y) {
  if (meets_open_cell(a, b, x, y)) return 0;
  auto point_box = [&](Vec2 p) {
    double dx = std::max({x - p.x(), 0.0, p.x() - (x + 1)}), dy = std::max({y - p.y(), 0.0, p.y() - (y + 1)});
    return std::hypot(dx, dy);
  };
  auto point_seg = [&](Vec2 p) {
    Vec2 d = b - a;
    double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    return (a + t * d - p).norm();
  };
  double best = std::min(point_box(a), point_box(b));
  for (Vec2 c : {Vec2(x, y), Vec2(x + 1, y), Vec2(x, y + 1), Vec2(x + 1, y + 1)}) best = std::min(best, point_seg(c));
  return best;
}

}  // namespace reference
