// Fast method: a sparse visibility graph (the tangent visibility graph of Oh &
// Leong's SVG) whose nodes are the convex corners of the obstacles and, when the
// squeeze is allowed, the points where obstacles touch diagonally. An edge joins
// two nodes that see each other and whose line is tangent to the obstacles at
// both ends; no shortest path uses any other edge, because a taut string bends
// only around a convex corner it touches. Each node's edges are computed the
// first time a search expands it (a visibility scan) and cached, so building a
// map costs one pass over its cells and queries share the work. A* with the
// Euclidean heuristic searches the graph; S and D join it through scans of
// their own.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autodrone::planner {
namespace {

using detail::Pt;

class FastPlanner final : public PlannerImpl {
 public:
  FastPlanner(const Grid& grid, bool allow_squeeze) : occ_(grid, allow_squeeze) {
    const int W = occ_.width(), H = occ_.height();
    node_at_.assign(static_cast<std::size_t>(W + 1) * static_cast<std::size_t>(H + 1), -1);
    nodes_.lines.resize(static_cast<std::size_t>(H) + 1);
    // Two passes: count, size every array once, then append in lattice order
    // (which is each line's x order).
    std::size_t count = 0;
    std::vector<std::size_t> per_line(static_cast<std::size_t>(H) + 1, 0);
    for (int Y = 0; Y <= H; ++Y)
      for (int X = 0; X <= W; ++X)
        if (is_node(X, Y)) { ++count; ++per_line[static_cast<std::size_t>(Y)]; }
    pos_.reserve(count); quad_.reserve(count); alive_.reserve(count); done_.reserve(count);
    first_look_.reserve(count); box_.reserve(count); edges_.reserve(count);
    for (int Y = 0; Y <= H; ++Y) {
      nodes_.lines[static_cast<std::size_t>(Y)].reserve(per_line[static_cast<std::size_t>(Y)]);
      for (int X = 0; X <= W; ++X)
        if (is_node(X, Y)) add_node(X, Y, /*in_order=*/true);
    }
  }

  const detail::Occupancy& occupancy() const override { return occ_; }

  double warm_up() override {
    auto t0 = std::chrono::steady_clock::now();
    for (std::uint32_t id = 0; id < pos_.size(); ++id)
      if (alive_[id] && !done_[id]) expand_edges(id);
    return detail::elapsed_us(t0);
  }

  void changed(const Grid& grid, int x0, int y0, int x1, int y1) override {
    occ_.refresh(grid, y0, y1);
    const int W = occ_.width(), H = occ_.height();
    // Lattice points around the changed cells may change class.
    for (int Y = std::max(0, y0); Y <= std::min(H, y1 + 1); ++Y)
      for (int X = std::max(0, x0); X <= std::min(W, x1 + 1); ++X) {
        std::int32_t& id = node_at_[lattice(X, Y)];
        const bool want = is_node(X, Y);
        if (want && id < 0) {
          add_node(X, Y);
        } else if (want && quad_[static_cast<std::size_t>(id)] != occ_.quad_mask(X, Y)) {
          // Still a node, but its obstacle turned: tangents differ.
          quad_[static_cast<std::size_t>(id)] = occ_.quad_mask(X, Y);
          drop_edges(static_cast<std::uint32_t>(id));
        } else if (!want && id >= 0) {
          auto& line = nodes_.lines[static_cast<std::size_t>(Y)];
          line.erase(std::find_if(line.begin(), line.end(), [&](auto& n) { return n.second == static_cast<std::uint32_t>(id); }));
          alive_[static_cast<std::size_t>(id)] = 0;
          --live_nodes_;
          drop_edges(static_cast<std::uint32_t>(id));
          id = -1;
        }
      }
    // Every cached scan that looked at the changed area is stale.
    for (std::uint32_t id = 0; id < pos_.size(); ++id) {
      if (!done_[id]) continue;
      const detail::ScanBox& b = box_[id];
      if (b.x1 < x0 || b.x0 > x1 + 1 || b.y1 < y0 || b.y0 > y1 + 1) continue;
      drop_edges(id);
    }
  }

  void plan(Pt s, Pt d, PlanResult& out) override {
    const std::size_t n = pos_.size();
    const std::uint32_t S = static_cast<std::uint32_t>(n), D = S + 1;
    if (search_.size() < n + 2) search_.resize(n + 2);
    ++query_;
    out.vertices = live_nodes_ + 2;
    out.expanded = 0;
    if (segment_free(occ_, s, d)) {
      out.status = Status::found;
      out.waypoints = {Vec2(s.x, s.y), Vec2(d.x, d.y)};
      out.edges = edge_count_;
      return;
    }
    heap_.clear();
    auto relax = [&](std::uint32_t v, double gv, std::uint32_t from, Pt pv) {
      NodeSearch& sv = search_[v];
      if (sv.seen == query_ && (sv.closed == query_ || sv.g <= gv)) return;
      sv.seen = query_;
      sv.g = gv;
      sv.parent = from;
      heap_.push(gv + detail::dist(pv, d), v);
    };
    search_[S] = {0.0, S, query_, query_};
    detail::scan_visible(occ_, nodes_, s, [&](std::uint32_t v, int X, int Y) {
      if (!tangent(v, X - s.x, Y - s.y)) return;
      Pt pv{double(X), double(Y)};
      relax(v, detail::dist(s, pv), S, pv);
    });
    bool reached = false;
    while (!heap_.empty()) {
      auto [f, u] = heap_.pop();
      if (search_[u].closed == query_) continue;
      search_[u].closed = query_;
      if (u == D) { reached = true; break; }
      ++out.expanded;
      // The next node to expand is probably the heap's top: start loading its
      // edge list now, the search's main cache miss.
      if (!heap_.empty() && heap_.items[0].second < n) {
        const auto& next = edges_[heap_.items[0].second];
        __builtin_prefetch(next.data());
      }
      const Pt pu = pos_[u];
      const Pt pp = search_[u].parent == S ? s : pos_[search_[u].parent];
      // The last leg: only from a node where turning towards D is taut.
      const double gu = search_[u].g;
      if (search_[D].closed != query_ && taut(u, pp, pu, d) && segment_free(occ_, pu, d)) relax(D, gu + detail::dist(pu, d), u, d);
      auto consider = [&](std::uint32_t v, Pt pv) {
        if (search_[v].closed != query_ && taut(u, pp, pu, pv)) relax(v, gu + detail::dist(pu, pv), u, pv);
      };
      Pt from, to;
      taut_wedge(u, pp, pu, from, to);
      if (!done_[u] && first_look_[u] == 0) {
        // First time this node is expanded: scan only the wedge a taut path can
        // leave it by. A node expanded again gets its full, cached scan.
        first_look_[u] = 1;
        detail::scan_wedge(occ_, nodes_, pu, from, to, [&](std::uint32_t v, int X, int Y) {
          const Pt pv{double(X), double(Y)};
          if (tangent(v, X - pu.x, Y - pu.y)) consider(v, pv);
        });
        continue;
      }
      if (!done_[u]) expand_edges(u);
      for_each_edge_in_wedge(u, from, to, [&](std::uint32_t v) { consider(v, pos_[v]); });
    }
    out.edges = edge_count_;
    if (!reached) {
      out.status = Status::unreachable;
      out.reason = "no obstacle-free path joins the endpoints";
      return;
    }
    out.status = Status::found;
    std::vector<Pt> rev;
    for (std::uint32_t v = D; v != S; v = search_[v].parent) rev.push_back(v == D ? d : pos_[v]);
    rev.push_back(s);
    out.waypoints.clear();
    for (auto it = rev.rbegin(); it != rev.rend(); ++it) out.waypoints.emplace_back(it->x, it->y);
  }

 private:
  std::size_t lattice(int X, int Y) const {
    return static_cast<std::size_t>(Y) * static_cast<std::size_t>(occ_.width() + 1) + static_cast<std::size_t>(X);
  }
  // A convex corner (one of the four cells blocked) or, with the squeeze, a pinch.
  bool is_node(int X, int Y) const {
    const std::uint8_t m = occ_.quad_mask(X, Y);
    if (m == detail::kQ0 || m == detail::kQ1 || m == detail::kQ2 || m == detail::kQ3) return true;
    return occ_.allow_squeeze() && occ_.is_pinch(X, Y);
  }
  // in_order: the caller appends in increasing x on each line (construction).
  void add_node(int X, int Y, bool in_order = false) {
    const auto id = static_cast<std::uint32_t>(pos_.size());
    pos_.push_back({double(X), double(Y)});
    quad_.push_back(occ_.quad_mask(X, Y));
    alive_.push_back(1);
    done_.push_back(0);
    first_look_.push_back(0);
    box_.push_back({});
    edges_.emplace_back();
    node_at_[lattice(X, Y)] = static_cast<std::int32_t>(id);
    auto& line = nodes_.lines[static_cast<std::size_t>(Y)];
    if (in_order) line.emplace_back(X, id);
    else line.insert(std::upper_bound(line.begin(), line.end(), std::make_pair(X, id)), {X, id});
    ++live_nodes_;
  }
  void drop_edges(std::uint32_t id) {
    if (!done_[id]) return;
    edge_count_ -= edges_[id].size();
    edges_[id].clear();
    edges_[id].shrink_to_fit();
    done_[id] = 0;
  }
  // The line through node v with direction (dx, dy) is tangent to the blocked
  // cells at v: it enters none of them near v.
  bool tangent(std::uint32_t v, double dx, double dy) const {
    const std::uint8_t m = quad_[v];
    const double p = dx * dy;
    if ((m & (detail::kQ0 | detail::kQ2)) && p > 0) return false;
    if ((m & (detail::kQ1 | detail::kQ3)) && p < 0) return false;
    return true;
  }
  // A shortest path bends at u only around u's obstacle: p -> u -> v is taut if
  // a blocked quadrant at u lies inside the turn. (A bend with the obstacle on
  // the outside can be shortcut, so no shortest path has one, ties included.)
  bool taut(std::uint32_t u, Pt p, Pt pu, Pt pv) const {
    const double ax = pu.x - p.x, ay = pu.y - p.y, bx = pv.x - pu.x, by = pv.y - pu.y;
    const double turn = ax * by - ay * bx;
    if (turn == 0) return ax * bx + ay * by > 0;  // straight on
    static constexpr double qx[4] = {1, -1, -1, 1}, qy[4] = {1, 1, -1, -1};
    const std::uint8_t m = quad_[u];
    for (int q = 0; q < 4; ++q) {
      if (!(m & (1u << q))) continue;
      const double c1 = bx * qy[q] - by * qx[q];    // b x q
      const double c2 = qx[q] * -ay - qy[q] * -ax;  // q x (-a)
      if (turn > 0 ? (c1 > 0 && c2 > 0) : (c1 < 0 && c2 < 0)) return true;
    }
    return false;
  }
  // The directions a taut path arriving at node u along pp -> pu can leave by:
  // from straight on, turning towards one of u's obstacle cells, up to that
  // cell's edge. For a convex corner that is at most 135 degrees; for a pinch
  // point the union of the turns around its two cells is the free quadrant
  // ahead. If the path cannot bend at u the wedge is the ray straight on and
  // the result false.
  bool taut_wedge(std::uint32_t u, Pt pp, Pt pu, Pt& from, Pt& to) const {
    static constexpr double qx[4] = {1, -1, -1, 1}, qy[4] = {1, 1, -1, -1};
    const Pt a{pu.x - pp.x, pu.y - pp.y};
    from = a;
    to = a;
    bool any = false;
    for (int q = 0; q < 4; ++q) {
      if (!(quad_[u] & (1u << q))) continue;
      const double side = a.x * qy[q] - a.y * qx[q];
      // The cell's edges at u: clockwise and counter-clockwise of its diagonal.
      if (side > 0) { to = {(qx[q] + qy[q]) / 2, (qy[q] - qx[q]) / 2}; any = true; }
      if (side < 0) { from = {(qx[q] - qy[q]) / 2, (qy[q] + qx[q]) / 2}; any = true; }
    }
    return any;
  }
  // Pseudo-angle in [0, 4), increasing counter-clockwise from +x: monotone in
  // the true angle and free of trigonometry.
  static float diamond(double dx, double dy) {
    double d;
    if (dy >= 0) d = dx >= 0 ? dy / (dx + dy) : 1 - dx / (-dx + dy);
    else d = dx < 0 ? 2 - dy / (-dx - dy) : 3 + dx / (dx - dy);
    return static_cast<float>(d);
  }
  // Cached edges in the closed wedge from -> to (counter-clockwise, < 180 deg).
  // The key range is widened past float rounding: callers test tautness exactly.
  template <class F>
  void for_each_edge_in_wedge(std::uint32_t u, Pt from, Pt to, F&& f) const {
    const auto& e = edges_[u];
    constexpr float slack = 1e-5f;
    const float lo = diamond(from.x, from.y) - slack, hi = diamond(to.x, to.y) + slack;
    auto first_at_least = [&](float a) {
      return std::lower_bound(e.begin(), e.end(), a, [](const Edge& x, float v) { return x.key < v; });
    };
    auto first_above = [&](float a) {
      return std::upper_bound(e.begin(), e.end(), a, [](float v, const Edge& x) { return v < x.key; });
    };
    auto run = [&](auto b, auto end) {
      for (; b != end; ++b) f(b->to);
    };
    if (lo <= hi && lo >= 0 && hi < 4) {
      run(first_at_least(lo), first_above(hi));
    } else {  // the wedge wraps through +x
      run(first_at_least(lo < 0 ? lo + 4 : lo), e.end());
      run(e.begin(), first_above(hi >= 4 ? hi - 4 : hi));
    }
  }
  void expand_edges(std::uint32_t u) {
    const Pt pu = pos_[u];
    auto& out = edges_[u];
    box_[u] = detail::scan_visible(occ_, nodes_, pu, [&](std::uint32_t v, int X, int Y) {
      const double dx = X - pu.x, dy = Y - pu.y;
      if (tangent(u, dx, dy) && tangent(v, dx, dy)) out.push_back({diamond(dx, dy), v});
    });
    std::sort(out.begin(), out.end(), [](const Edge& a, const Edge& b) { return a.key < b.key; });
    done_[u] = 1;
    edge_count_ += out.size();
  }

  detail::Occupancy occ_;
  detail::LineNodes nodes_;
  std::vector<std::int32_t> node_at_;
  std::vector<Pt> pos_;
  std::vector<std::uint8_t> quad_, alive_, done_, first_look_;
  std::vector<detail::ScanBox> box_;
  struct Edge {
    float key;  // direction from the node as a pseudo-angle (see diamond)
    std::uint32_t to;
  };
  std::vector<std::vector<Edge>> edges_;  // sorted by angle
  std::size_t edge_count_ = 0, live_nodes_ = 0;
  // Per-query scratch, sized to the node count and reused (generation stamps).
  struct NodeSearch {  // one cache line's worth per node, touched together
    double g = 0;
    std::uint32_t parent = 0;
    std::uint32_t seen = 0;    // query that set g
    std::uint32_t closed = 0;  // query that expanded it
  };
  std::vector<NodeSearch> search_;
  std::uint32_t query_ = 0;
  detail::MinHeap heap_;
};

}  // namespace

std::unique_ptr<PlannerImpl> make_fast_planner(const Grid& grid, bool allow_squeeze) {
  return std::make_unique<FastPlanner>(grid, allow_squeeze);
}

}  // namespace autodrone::planner
