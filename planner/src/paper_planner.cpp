// The paper's method, kept faithful so it can be compared with the paper
// (Jana & Jana, section "Destination to Base-Station Shortest Path"):
//  1. Obstacle graph G_O: every corner of an obstacle cell is a vertex; corners
//     shared by four obstacle cells (cells outside the map count as obstacles)
//     are marked and skipped; G_O's edges are the sides of obstacle cells, and
//     those shared by two obstacle cells are the blocking edges.
//  2. Visibility between two unmarked vertices S_in and D_in, D_in to the right
//     of S_in, by the four cases: vertical and horizontal (no blocking edge on
//     the line), +-45 degrees (no obstacle cell whose lower-left / upper-left
//     corner lies on the line), and the generic case by a clockwise rotating
//     sweep line pivoted at S_in over the vertices in decreasing slope, with the
//     list L_cr of critical edges (edges the sweep line currently crosses):
//     D_in is visible if no critical edge properly crosses S_in-D_in.
//  3. The visibility graph with Euclidean weights, then Dijkstra from S to D.
// S and D need not be corners: they are joined to the graph by the exact
// segment test, since the four cases assume lattice points.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace autodrone::planner {
namespace {

using detail::Pt;

struct Vertex {
  int x = 0, y = 0;
};

class PaperPlanner final : public PlannerImpl {
 public:
  PaperPlanner(const Grid& grid, bool allow_squeeze) : occ_(grid, allow_squeeze) { build(); }

  double warm_up(unsigned) override { return 0.0; }  // the graph is complete after construction
  const detail::Occupancy& occupancy() const override { return occ_; }
  PlannerStats stats() const override {
    PlannerStats st;
    st.nodes = verts_.size();
    st.caching = false;  // nothing is built lazily
    return st;
  }
  void changed(const Grid& grid, int, int y0, int, int y1) override {
    // The paper recomputes its graphs from scratch; so does this method.
    occ_.refresh(grid, y0, y1);
    build();
  }

  void plan(Pt s, Pt d, PlanResult& out) override {
    const std::size_t n = verts_.size();
    const std::uint32_t S = static_cast<std::uint32_t>(n), D = S + 1;
    out.vertices = targets_ + 2;
    out.edges = edge_count_;
    // Edges of S and D, by the exact segment test.
    std::vector<std::pair<std::uint32_t, double>> from_s, to_d;
    for (std::uint32_t v = 0; v < n; ++v) {
      if (!target_[v]) continue;
      const Pt pv{double(verts_[v].x), double(verts_[v].y)};
      if (segment_free(occ_, s, pv)) from_s.emplace_back(v, detail::dist(s, pv));
      if (segment_free(occ_, pv, d)) to_d.emplace_back(v, detail::dist(pv, d));
    }
    out.edges += from_s.size() + to_d.size();
    std::vector<double> dist_to_d(n, -1.0);
    for (auto [v, w] : to_d) dist_to_d[v] = w;
    std::vector<double> g(n + 2, std::numeric_limits<double>::infinity());
    std::vector<std::uint32_t> parent(n + 2, S);
    std::vector<std::uint8_t> closed(n + 2, 0);
    detail::MinHeap heap;
    g[S] = 0;
    heap.push(0, S);
    if (segment_free(occ_, s, d)) { g[D] = detail::dist(s, d); heap.push(g[D], D); }
    out.expanded = 0;
    while (!heap.empty()) {
      // Copies, not structured bindings: clang 14 (the fuzz build) cannot capture those in the lambda below.
      const auto popped = heap.pop();
      const auto gu = std::get<0>(popped);
      const auto u = std::get<1>(popped);
      if (closed[u]) continue;
      closed[u] = 1;
      if (u == D) break;
      ++out.expanded;
      auto relax = [&](std::uint32_t v, double w) {
        if (!closed[v] && gu + w < g[v]) { g[v] = gu + w; parent[v] = u; heap.push(g[v], v); }
      };
      if (u == S) {
        for (auto [v, w] : from_s) relax(v, w);
        continue;
      }
      for (auto [v, w] : adj_[u]) relax(v, w);
      if (dist_to_d[u] >= 0) relax(D, dist_to_d[u]);
    }
    if (!closed[D]) {
      out.status = Status::unreachable;
      out.reason = "no obstacle-free path joins the endpoints";
      return;
    }
    out.status = Status::found;
    std::vector<Pt> rev;
    for (std::uint32_t v = D; v != S; v = parent[v])
      rev.push_back(v == D ? d : Pt{double(verts_[v].x), double(verts_[v].y)});
    rev.push_back(s);
    out.waypoints.clear();
    for (auto it = rev.rbegin(); it != rev.rend(); ++it) out.waypoints.emplace_back(it->x, it->y);
  }

 private:
  std::size_t lattice(int X, int Y) const {
    return static_cast<std::size_t>(Y) * static_cast<std::size_t>(occ_.width() + 1) + static_cast<std::size_t>(X);
  }
  bool in_map_obstacle(int x, int y) const {
    return x >= 0 && y >= 0 && x < occ_.width() && y < occ_.height() && occ_.blocked(x, y);
  }
  // G_O's edge ids: 2 * lattice index of the lower/left end, + 0 horizontal, + 1 vertical.
  bool has_horizontal_edge(int X, int Y) const {  // (X,Y)-(X+1,Y)
    return X >= 0 && X < occ_.width() && (in_map_obstacle(X, Y) || in_map_obstacle(X, Y - 1));
  }
  bool has_vertical_edge(int X, int Y) const {  // (X,Y)-(X,Y+1)
    return Y >= 0 && Y < occ_.height() && (in_map_obstacle(X, Y) || in_map_obstacle(X - 1, Y));
  }
  bool blocking_vertical(int X, int y) const { return occ_.blocked(X - 1, y) && occ_.blocked(X, y); }
  bool blocking_horizontal(int x, int Y) const { return occ_.blocked(x, Y - 1) && occ_.blocked(x, Y); }
  bool pinch_forbidden(int X, int Y) const { return !occ_.allow_squeeze() && occ_.is_pinch(X, Y); }

  void build() {
    const int W = occ_.width(), H = occ_.height();
    verts_.clear();
    target_.clear();
    targets_ = 0;
    for (int Y = 0; Y <= H; ++Y)
      for (int X = 0; X <= W; ++X) {
        const bool corner = in_map_obstacle(X, Y) || in_map_obstacle(X - 1, Y) || in_map_obstacle(X - 1, Y - 1) ||
                            in_map_obstacle(X, Y - 1);
        if (!corner) continue;
        verts_.push_back({X, Y});
        const bool marked = occ_.quad_mask(X, Y) == 15;  // interior to a merged obstacle
        const bool t = !marked && !pinch_forbidden(X, Y);
        target_.push_back(t ? 1 : 0);
        targets_ += t;
      }
    adj_.assign(verts_.size(), {});
    edge_count_ = 0;
    slot_.assign(2 * static_cast<std::size_t>(W + 1) * static_cast<std::size_t>(H + 1), 0);
    for (std::uint32_t s = 0; s < verts_.size(); ++s)
      if (target_[s]) sweep_from(s);
  }

  // Neighbours of vertex v in G_O: the other ends of the obstacle-cell sides at v.
  template <class F>
  void for_each_edge(const Vertex& v, F&& f) const {
    if (has_horizontal_edge(v.x, v.y)) f(Vertex{v.x + 1, v.y}, 2 * lattice(v.x, v.y));
    if (has_horizontal_edge(v.x - 1, v.y)) f(Vertex{v.x - 1, v.y}, 2 * lattice(v.x - 1, v.y));
    if (has_vertical_edge(v.x, v.y)) f(Vertex{v.x, v.y + 1}, 2 * lattice(v.x, v.y) + 1);
    if (has_vertical_edge(v.x, v.y - 1)) f(Vertex{v.x, v.y - 1}, 2 * lattice(v.x, v.y - 1) + 1);
  }
  Vertex edge_end(std::size_t e, bool second) const {
    const std::size_t l = e / 2;
    const int X = static_cast<int>(l % static_cast<std::size_t>(occ_.width() + 1));
    const int Y = static_cast<int>(l / static_cast<std::size_t>(occ_.width() + 1));
    if (!second) return {X, Y};
    return (e & 1) ? Vertex{X, Y + 1} : Vertex{X + 1, Y};
  }

  static long long cross(long long ax, long long ay, long long bx, long long by) { return ax * by - ay * bx; }
  static int sweep_class(int dx, int dy) { return dx == 0 ? (dy > 0 ? 0 : 2) : 1; }

  // Visibility of every vertex right of s (x greater, or equal x and above).
  void sweep_from(std::uint32_t s_id) {
    const Vertex s = verts_[s_id];
    order_.clear();
    for (std::uint32_t v = 0; v < verts_.size(); ++v) {
      const Vertex& p = verts_[v];
      if (p.x < s.x || (p.x == s.x && p.y == s.y)) continue;
      const int dx = p.x - s.x, dy = p.y - s.y;
      // Decreasing slope = decreasing pseudo-angle dy / (dx + |dy|) in [-1, 1];
      // collinear lattice points share the same rational, hence the same double.
      order_.push_back({-double(dy) / (dx + std::abs(dy)), dx * dx + dy * dy, v});
    }
    // Straight up first, then clockwise; ties nearer first.
    std::sort(order_.begin(), order_.end(), [](const SweepEvent& a, const SweepEvent& b) {
      return a.key != b.key ? a.key < b.key : a.dist2 < b.dist2;
    });
    critical_.clear();
    int group_dx = 0, group_dy = 0, group_class = -1;
    bool group_pinched = false;
    for (const SweepEvent& ev : order_) {
      const std::uint32_t v = ev.vertex;
      const Vertex p = verts_[v];
      const int dx = p.x - s.x, dy = p.y - s.y;
      const int cls = sweep_class(dx, dy);
      if (cls != group_class || cross(group_dx, group_dy, dx, dy) != 0) {
        group_class = cls; group_dx = dx; group_dy = dy; group_pinched = false;
      }
      if (target_[v] && cls != 2 && visible(s, p, group_pinched)) {
        const double w = std::hypot(double(dx), double(dy));
        adj_[s_id].emplace_back(v, w);
        adj_[v].emplace_back(s_id, w);
        edge_count_ += 1;
      }
      if (pinch_forbidden(p.x, p.y)) group_pinched = true;
      // Update L_cr: clockwise edges join, anti-clockwise edges leave.
      for_each_edge(p, [&](Vertex w, std::size_t e) {
        if (w.x < s.x || (w.x == s.x && w.y == s.y)) return;
        const long long o = cross(dx, dy, w.x - s.x, w.y - s.y);
        if (o < 0 && !slot_[e]) {
          critical_.push_back(e);
          slot_[e] = static_cast<std::uint32_t>(critical_.size());  // position + 1
        } else if (o > 0 && slot_[e]) {
          const std::size_t at = slot_[e] - 1;  // swap with the last, then pop
          critical_[at] = critical_.back();
          slot_[critical_[at]] = static_cast<std::uint32_t>(at + 1);
          critical_.pop_back();
          slot_[e] = 0;
        }
      });
    }
    for (std::size_t e : critical_) slot_[e] = 0;
  }

  bool visible(const Vertex& s, const Vertex& t, bool group_pinched) const {
    const int dx = t.x - s.x, dy = t.y - s.y;
    if (dx == 0) {  // case 1: vertical
      for (int y = s.y; y < t.y; ++y)
        if (blocking_vertical(s.x, y) || (y > s.y && pinch_forbidden(s.x, y))) return false;
      return true;
    }
    if (dy == 0) {  // case 2: horizontal
      for (int x = s.x; x < t.x; ++x)
        if (blocking_horizontal(x, s.y) || (x > s.x && pinch_forbidden(x, s.y))) return false;
      return true;
    }
    if (dx == dy || dx == -dy) {  // case 3: +-45 degrees
      const int sy = dy > 0 ? 1 : -1;
      for (int k = 0; k < dx; ++k) {
        // +45: the cell whose lower-left corner is on the line; -45: upper-left.
        const int cx = s.x + k, cy = sy > 0 ? s.y + k : s.y - k - 1;
        if (occ_.blocked(cx, cy)) return false;
        if (k > 0 && pinch_forbidden(s.x + k, s.y + sy * k)) return false;
      }
      return true;
    }
    // case 4: generic, against the critical edges of the rotating sweep line.
    if (group_pinched) return false;
    for (std::size_t e : critical_) {
      const Vertex a = edge_end(e, false), b = edge_end(e, true);
      const long long o1 = cross(dx, dy, a.x - s.x, a.y - s.y), o2 = cross(dx, dy, b.x - s.x, b.y - s.y);
      if ((o1 > 0) == (o2 > 0) || o1 == 0 || o2 == 0) continue;
      const long long ex = b.x - a.x, ey = b.y - a.y;
      const long long o3 = cross(ex, ey, s.x - a.x, s.y - a.y), o4 = cross(ex, ey, t.x - a.x, t.y - a.y);
      if (o3 != 0 && o4 != 0 && (o3 > 0) != (o4 > 0)) return false;
    }
    return true;
  }

  detail::Occupancy occ_;
  std::vector<Vertex> verts_;
  std::vector<std::uint8_t> target_;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> adj_;
  std::size_t targets_ = 0, edge_count_ = 0;
  // Sweep scratch.
  struct SweepEvent {
    double key;      // pseudo-angle, increasing clockwise from straight up
    long long dist2; // squared distance from the source, for ties
    std::uint32_t vertex;
  };
  std::vector<SweepEvent> order_;
  std::vector<std::size_t> critical_;  // L_cr
  std::vector<std::uint32_t> slot_;    // per edge: position in L_cr + 1, or 0
};

}  // namespace

std::unique_ptr<PlannerImpl> make_paper_planner(const Grid& grid, bool allow_squeeze) {
  return std::make_unique<PaperPlanner>(grid, allow_squeeze);
}

}  // namespace autodrone::planner
