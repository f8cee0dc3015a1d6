// Room: airspace (see airspace.hpp).
#include "airspace.hpp"

#include "events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>

namespace autodrone::sim {

void build_statics(const ScenarioDef& sc, State& st) {
  const planner::Grid& truth = st.truth;
  st.static_rects.clear();
  std::vector<StaticBox> boxes;
  const int W = truth.width(), H = truth.height();
  const double p = truth.cell_size();
  std::vector<char> used(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0);
  auto bits_at = [&](int x, int y) { return truth.blocked(x, y) ? layer_bits(sc.layers, truth.obstacle_height(x, y)) : std::uint16_t{0}; };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::uint16_t bits = bits_at(x, y);
      if (!truth.blocked(x, y) || used[static_cast<std::size_t>(y) * W + x]) continue;
      int x1 = x;
      while (x1 + 1 < W && truth.blocked(x1 + 1, y) && !used[static_cast<std::size_t>(y) * W + x1 + 1] && bits_at(x1 + 1, y) == bits) ++x1;
      int y1 = y;
      for (;;) {
        if (y1 + 1 >= H) break;
        bool same = true;
        for (int k = x; k <= x1 && same; ++k)
          same = truth.blocked(k, y1 + 1) && !used[static_cast<std::size_t>(y1 + 1) * W + k] && bits_at(k, y1 + 1) == bits;
        if (!same) break;
        ++y1;
      }
      double tallest = 0;
      for (int yy = y; yy <= y1; ++yy)
        for (int xx = x; xx <= x1; ++xx) {
          used[static_cast<std::size_t>(yy) * W + xx] = 1;
          tallest = std::max(tallest, truth.obstacle_height(xx, yy));
        }
      st.static_rects.push_back({{Vec2(x * p, y * p), Vec2((x1 + 1) * p, y * p), Vec2((x1 + 1) * p, (y1 + 1) * p), Vec2(x * p, (y1 + 1) * p)}, tallest});
      boxes.push_back({x, y, x1, y1, p, bits});
    }
  st.physics.set_statics(boxes);
}

bool ground_free(const State& st, const Vec2& p) {
  const planner::Grid& truth = st.truth;
  const double c = truth.cell_size();
  const int x = std::min(static_cast<int>(p.x() / c), truth.width() - 1), y = std::min(static_cast<int>(p.y() / c), truth.height() - 1);
  return !truth.blocked(x, y);
}

double roof_at(const State& st, const Vec2& p) {
  const planner::Grid& truth = st.truth;
  const double c = truth.cell_size();
  const int x = std::min(static_cast<int>(p.x() / c), truth.width() - 1), y = std::min(static_cast<int>(p.y() / c), truth.height() - 1);
  return truth.blocked(x, y) ? truth.obstacle_height(x, y) : 0.0;
}

bool clear_of_obstacles(const State& st, const Vec2& p, double r) {
  const planner::Grid& truth = st.truth;
  if (p.x() < r || p.y() < r || p.x() > truth.width_m() - r || p.y() > truth.height_m() - r) return false;
  const double c = truth.cell_size();
  const int x0 = static_cast<int>(std::floor((p.x() - r) / c)), x1 = static_cast<int>(std::floor((p.x() + r) / c));
  const int y0 = static_cast<int>(std::floor((p.y() - r) / c)), y1 = static_cast<int>(std::floor((p.y() + r) / c));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!truth.blocked(x, y)) continue;
      const double dx = std::max({x * c - p.x(), 0.0, p.x() - (x + 1) * c}), dy = std::max({y * c - p.y(), 0.0, p.y() - (y + 1) * c});
      if (dx * dx + dy * dy < r * r) return false;
    }
  return true;
}

bool can_start(const ScenarioDef& sc, const State& st, const Drone& d, double altitude) {
  const planner::Grid& truth = st.truth;
  const double r = sc.drone.radius + sc.clearance, c = truth.cell_size();
  const Vec2 p = d.view.position;
  const int x0 = static_cast<int>(std::floor((p.x() - r) / c)), x1 = static_cast<int>(std::floor((p.x() + r) / c));
  const int y0 = static_cast<int>(std::floor((p.y() - r) / c)), y1 = static_cast<int>(std::floor((p.y() + r) / c));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!truth.inside(x, y) || !truth.blocked(x, y) || truth.obstacle_height(x, y) <= altitude) continue;
      const double gx = std::max({x * c - p.x(), 0.0, p.x() - (x + 1) * c}), gy = std::max({y * c - p.y(), 0.0, p.y() - (y + 1) * c});
      if (gx * gx + gy * gy < r * r) return false;
    }
  return true;
}

planner::Planner& global_planner(const ScenarioDef& sc, State& st, int layer) {
  auto& p = st.global[layer];
  if (!p) {
    planner::PlannerDef def;
    def.clearance_m = sc.drone.radius + sc.clearance;
    p = std::make_unique<planner::Planner>(st.truth.at_altitude(sc.layers[static_cast<std::size_t>(layer)]).refined(st.refine), def);
  }
  return *p;
}

planner::PlanResult plan_or_throw(planner::Planner& pl, const Vec2& from, const Vec2& to) {
  planner::PlanResult r = pl.plan(from, to);
  if (r.status == planner::Status::out_of_memory) throw std::bad_alloc();
  return r;
}

std::optional<std::string> check_area(const State& st, const planner::Polygon& area, bool add) {
  if (area.points.size() < 3) return "polygon needs at least 3 points";
  for (const Vec2& v : area.points)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) return "a polygon point is not finite";
  if (add && !(std::isfinite(area.height_m) && area.height_m > 0)) return "height_m must be a finite number > 0";
  if (st.truth.cells_under_hull(area.points).empty()) return "the polygon covers no cell of the map";
  return std::nullopt;
}

namespace {

// The cells under an area grown by a margin (a conservative square growth),
// as a bitmap over their bounding box, for quick tests of points.
struct GrownArea {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  double cell = 1;
  std::vector<char> in;
  bool contains(const Vec2& p) const {
    const int x = static_cast<int>(std::floor(p.x() / cell)) - x0, y = static_cast<int>(std::floor(p.y() / cell)) - y0;
    return x >= 0 && y >= 0 && x < w && y < h && in[static_cast<std::size_t>(y) * w + x];
  }
};

GrownArea grow(const State& st, const std::vector<planner::Cell>& cells, double margin) {
  GrownArea g;
  g.cell = st.truth.cell_size();
  if (cells.empty()) return g;
  const int k = static_cast<int>(std::ceil(margin / g.cell));
  int x1 = cells[0].x, y1 = cells[0].y;
  g.x0 = x1;
  g.y0 = y1;
  for (const planner::Cell& c : cells) { g.x0 = std::min(g.x0, c.x); x1 = std::max(x1, c.x); g.y0 = std::min(g.y0, c.y); y1 = std::max(y1, c.y); }
  g.x0 -= k;
  g.y0 -= k;
  g.w = x1 + k - g.x0 + 1;
  g.h = y1 + k - g.y0 + 1;
  g.in.assign(static_cast<std::size_t>(g.w) * static_cast<std::size_t>(g.h), 0);
  for (const planner::Cell& c : cells)
    for (int y = c.y - k; y <= c.y + k; ++y)
      for (int x = c.x - k; x <= c.x + k; ++x) g.in[static_cast<std::size_t>(y - g.y0) * g.w + (x - g.x0)] = 1;
  return g;
}

// The cruising drone's leg, from where it is, comes into the area within `range` m.
bool leg_enters(const Drone& d, const GrownArea& g, double range) {
  Vec2 at = d.view.position;
  double done = 0;
  const double step = g.cell / 2;
  for (std::size_t k = d.next_index; k < d.waypoints.size() && done <= range; ++k) {
    const Vec2 to = d.waypoints[k] - at;
    const double len = to.norm();
    for (double s = 0; s < len && done + s <= range; s += step)
      if (g.contains(at + to * (s / len))) return true;
    done += len;
    at = d.waypoints[k];
  }
  return done <= range && g.contains(at);
}

// A flying drone below the area's height is within its clearance of a cell
// under it, or cruises toward it and could not stop short of it: its
// stopping distance, a second of flight and its clearance.
bool area_has_drone(const ScenarioDef& sc, const State& st, const planner::Polygon& area, const std::vector<planner::Cell>& cells) {
  if (cells.empty()) return false;
  int x0 = cells[0].x, x1 = x0, y0 = cells[0].y, y1 = y0;
  for (const planner::Cell& c : cells) { x0 = std::min(x0, c.x); x1 = std::max(x1, c.x); y0 = std::min(y0, c.y); y1 = std::max(y1, c.y); }
  const double p = st.truth.cell_size(), m = sc.drone.radius + sc.clearance;
  const GrownArea grown = grow(st, cells, m);
  for (const Drone& d : st.drones) {
    if (!st.physics.drone_enabled(d.view.id) || d.view.altitude >= area.height_m) continue;
    const Vec2 q = d.view.position;
    const double v = d.view.velocity.norm(), ahead = v * v / (2 * 2 * sc.drone.acceleration) + v;
    if (d.view.phase == Phase::cruise && leg_enters(d, grown, ahead)) return true;
    if (q.x() < x0 * p - m || q.x() > (x1 + 1) * p + m || q.y() < y0 * p - m || q.y() > (y1 + 1) * p + m) continue;
    for (const planner::Cell& c : cells) {
      const double dx = std::max({c.x * p - q.x(), 0.0, q.x() - (c.x + 1) * p}), dy = std::max({c.y * p - q.y(), 0.0, q.y() - (c.y + 1) * p});
      if (dx * dx + dy * dy < m * m) return true;
    }
  }
  return false;
}

// After an addition: drones whose legs run into it brake and plan again.
void replan_legs_into(const ScenarioDef& sc, State& st, const planner::Polygon& area) {
  const GrownArea grown = grow(st, st.truth.cells_under_hull(area.points), sc.drone.radius + sc.clearance);
  for (Drone& d : st.drones)
    if (d.view.phase == Phase::cruise && !d.braking && d.view.altitude < area.height_m && leg_enters(d, grown, std::numeric_limits<double>::infinity())) {
      d.braking = true;
      d.evading = false;
      emit(st, EventType::replanned, d.view.id, d.view.order, "obstacle added ahead", d.view.position);
    }
}

// The change itself, on the cells under the area (no drone is in the way).
void apply_area(const ScenarioDef& sc, State& st, const planner::Polygon& area, const std::vector<planner::Cell>& cells, bool add,
                const std::string& by) {
  for (const planner::Cell& c : cells) st.truth.set(c.x, c.y, add, area.height_m);
  build_statics(sc, st);
  st.global.clear();
  ++st.map_version;
  emit(st, add ? EventType::obstacle_added : EventType::obstacle_removed, -1, "", by, area.points.front());
  if (add) replan_legs_into(sc, st, area);
}

}  // namespace

void change_area(const ScenarioDef& sc, State& st, const planner::Polygon& area, bool add, const std::string& by) {
  std::vector<planner::Cell> cells = st.truth.cells_under_hull(area.points);
  if (add && area_has_drone(sc, st, area, cells)) {
    st.deferred.push_back({area, by, std::move(cells)});
    return;
  }
  apply_area(sc, st, area, cells, add, by);
}

void apply_deferred_additions(const ScenarioDef& sc, State& st) {
  for (std::size_t k = 0; k < st.deferred.size();) {
    if (area_has_drone(sc, st, st.deferred[k].area, st.deferred[k].cells)) { ++k; continue; }
    // Checked just now: applied on its cells as they were found, not found
    // and checked again.
    const State::DeferredAddition waiting = std::move(st.deferred[k]);
    st.deferred.erase(st.deferred.begin() + static_cast<std::ptrdiff_t>(k));
    apply_area(sc, st, waiting.area, waiting.cells, true, waiting.by);
  }
}

}  // namespace autodrone::sim
