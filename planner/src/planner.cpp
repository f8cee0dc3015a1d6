#include "autodrone/planner/planner.hpp"

#include "planner_impl.hpp"

#include <cmath>
#include <new>
#include <numbers>
#include <optional>
#include <sstream>

namespace autodrone::planner {

const char* to_string(Status s) {
  switch (s) {
    case Status::found: return "found";
    case Status::unreachable: return "unreachable";
    case Status::invalid_endpoint: return "invalid_endpoint";
    case Status::out_of_memory: return "out_of_memory";
  }
  return "?";
}

const char* to_string(Method m) { return m == Method::paper ? "paper" : "fast"; }

double heading_deg(const Vec2& a, const Vec2& b) {
  double h = std::atan2(b.y() - a.y(), b.x() - a.x()) * 180.0 / std::numbers::pi;
  if (h < 0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

namespace {

std::unique_ptr<PlannerImpl> make_impl(const Grid& g, const PlannerDef& def) {
  return def.method == Method::paper ? make_paper_planner(g, def.allow_squeeze) : make_fast_planner(g, def.allow_squeeze, def.landmarks);
}

std::string fmt_point(const Vec2& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

}  // namespace

struct Planner::State {
  Grid original;                 // as given
  std::optional<Grid> inflated;  // by the clearance, if there is one (a copy saved otherwise)
  std::unique_ptr<PlannerImpl> engine;  // null only after a query ran out of memory (see plan)
  const Grid& search() const { return inflated ? *inflated : original; }
  // The engine, built again from the grid if it was dropped (throws std::bad_alloc).
  PlannerImpl& engine_now(const PlannerDef& def) {
    if (!engine) engine = make_impl(search(), def);
    return *engine;
  }
};

// The build time counts the grid's copy, when there is one.
Planner::Planner(const Grid& grid, PlannerDef def) : def_(def) {
  const auto t0 = std::chrono::steady_clock::now();
  build(Grid(grid));
  build_us_ = detail::elapsed_us(t0);
}

Planner::Planner(Grid&& grid, PlannerDef def) : def_(def) {
  const auto t0 = std::chrono::steady_clock::now();
  build(std::move(grid));
  build_us_ = detail::elapsed_us(t0);
}

void Planner::build(Grid&& grid) {
  if (!(def_.clearance_m >= 0) || !std::isfinite(def_.clearance_m))
    throw MapError("clearance must be a finite number of metres >= 0");
  if (def_.landmarks < 0 || def_.landmarks > PlannerDef::kMaxLandmarks)
    throw MapError("landmarks must be 0 to " + std::to_string(PlannerDef::kMaxLandmarks) + ", not " + std::to_string(def_.landmarks));
  state_ = std::make_unique<State>();
  state_->original = std::move(grid);
  if (def_.clearance_m > 0) state_->inflated = state_->original.inflated(def_.clearance_m);
  state_->engine = make_impl(state_->search(), def_);
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

double Planner::warm_up(unsigned threads) { return state_->engine_now(def_).warm_up(threads); }

PlannerStats Planner::stats() const { return state_->engine ? state_->engine->stats() : PlannerStats{}; }

const Grid& Planner::grid() const { return state_->original; }
const Grid& Planner::search_grid() const { return state_->search(); }


PlanResult Planner::plan(const Vec2& from, const Vec2& to) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    return plan_or_throw(from, to);
  } catch (const std::bad_alloc&) {
    // A search cut short can leave the engine's caches half made (a list
    // of edges taken but not filled): none of it is kept. Freeing it first
    // gives the build back the most room.
    state_->engine.reset();
    try {
      state_->engine_now(def_);
    } catch (const std::bad_alloc&) {
      // Left dropped: the next call builds it.
    }
    PlanResult out;
    out.status = Status::out_of_memory;
    out.build_us = build_us_;
    try {
      out.reason = "the query ran out of memory; the planner's map data was built again (any warm-up is lost)";
    } catch (const std::bad_alloc&) {
      // No room even for the reason: the status says it.
    }
    out.query_us = detail::elapsed_us(t0);
    return out;
  }
}

PlanResult Planner::plan_or_throw(const Vec2& from, const Vec2& to) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult out;
  out.build_us = build_us_;
  PlannerImpl& engine = state_->engine_now(def_);
  const State& g = *state_;
  const double p = g.search().cell_size();
  auto check = [&](const Vec2& pt, const char* name) -> bool {
    if (!std::isfinite(pt.x()) || !std::isfinite(pt.y())) {
      out.reason = std::string(name) + " is not a finite point";
      return false;
    }
    if (pt.x() < 0 || pt.y() < 0 || pt.x() > g.search().width_m() || pt.y() > g.search().height_m()) {
      out.reason = std::string(name) + " " + fmt_point(pt) + " is outside the map [0, " + std::to_string(g.search().width_m()) +
                   "] x [0, " + std::to_string(g.search().height_m()) + "] m";
      return false;
    }
    const detail::Pt c{pt.x() / p, pt.y() / p};
    if (!engine.occupancy().point_free(c)) {
      // Word the reason by what the point fails: the map, the clearance, the squeeze.
      if (!detail::point_in_free_cells(g.original, c, true))
        out.reason = std::string(name) + " " + fmt_point(pt) + " is inside an obstacle (cell " +
                     std::to_string(static_cast<int>(std::floor(c.x))) + ", " + std::to_string(static_cast<int>(std::floor(c.y))) + ")";
      else if (!detail::point_in_free_cells(g.search(), c, true))
        out.reason = std::string(name) + " " + fmt_point(pt) + " is closer than the clearance " + std::to_string(def_.clearance_m) +
                     " m to an obstacle";
      else
        out.reason = std::string(name) + " " + fmt_point(pt) + " is a point where obstacles touch diagonally and the squeeze is forbidden";
      return false;
    }
    return true;
  };
  const bool start_ok = check(from, "start");
  if (!start_ok || !check(to, "destination")) {
    out.status = Status::invalid_endpoint;
    out.bad_endpoint = start_ok ? Endpoint::destination : Endpoint::start;
    out.query_us = detail::elapsed_us(t0);
    return out;
  }
  const detail::Pt s{from.x() / p, from.y() / p}, d{to.x() / p, to.y() / p};
  if (s.x == d.x && s.y == d.y) {
    out.status = Status::found;
    out.waypoints = {from, to};
    out.headings_deg = {0.0};
  } else {
    out.waypoints.clear();
    PlanResult raw;
    engine.plan(s, d, raw);
    out.status = raw.status;
    out.reason = raw.reason;
    out.vertices = raw.vertices;
    out.edges = raw.edges;
    out.expanded = raw.expanded;
    if (raw.found()) {
      out.waypoints.reserve(raw.waypoints.size());
      out.headings_deg.reserve(raw.waypoints.size() - 1);
      for (std::size_t i = 0; i < raw.waypoints.size(); ++i) {
        // Exact endpoints as given; interior points are corners, scaled.
        if (i == 0) out.waypoints.push_back(from);
        else if (i + 1 == raw.waypoints.size()) out.waypoints.push_back(to);
        else out.waypoints.emplace_back(raw.waypoints[i].x() * p, raw.waypoints[i].y() * p);
      }
      for (std::size_t i = 0; i + 1 < out.waypoints.size(); ++i) {
        out.length += (out.waypoints[i + 1] - out.waypoints[i]).norm();
        out.headings_deg.push_back(heading_deg(out.waypoints[i], out.waypoints[i + 1]));
      }
    }
  }
  out.query_us = detail::elapsed_us(t0);
  return out;
}

double Planner::update(std::span<const CellChange> changes) {
  auto t0 = std::chrono::steady_clock::now();
  if (changes.empty()) return 0.0;
  State& g = *state_;
  int x0 = g.original.width(), y0 = g.original.height(), x1 = -1, y1 = -1;
  for (const CellChange& c : changes) {
    if (!g.original.inside(c.cell.x, c.cell.y)) continue;
    g.original.set(c.cell.x, c.cell.y, c.blocked, c.height_m);
    x0 = std::min(x0, c.cell.x); x1 = std::max(x1, c.cell.x);
    y0 = std::min(y0, c.cell.y); y1 = std::max(y1, c.cell.y);
  }
  if (x1 < 0) return detail::elapsed_us(t0);
  if (def_.clearance_m > 0) {
    // Recompute the inflation only around the changed cells.
    const double r = def_.clearance_m / g.original.cell_size();
    const int k = static_cast<int>(std::ceil(r)) + 1;
    x0 -= k; y0 -= k; x1 += k; y1 += k;
    for (int y = std::max(0, y0); y <= std::min(g.original.height() - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(g.original.width() - 1, x1); ++x) {
        bool blocked = false;
        double h = 0;
        for (int dy = -k; dy <= k; ++dy)
          for (int dx = -k; dx <= k; ++dx) {
            if (!g.original.inside(x + dx, y + dy) || !g.original.blocked(x + dx, y + dy)) continue;
            const double gx = std::max(0, std::abs(dx) - 1), gy = std::max(0, std::abs(dy) - 1);
            if ((dx == 0 && dy == 0) || gx * gx + gy * gy < r * r) {
              blocked = true;
              h = std::max(h, g.original.obstacle_height(x + dx, y + dy));
            }
          }
        g.inflated->set(x, y, blocked, h);
      }
  }
  // A dropped engine is built from the grid as it now is (see plan).
  if (state_->engine) state_->engine->changed(g.search(), x0, y0, x1, y1);
  return detail::elapsed_us(t0);
}

bool path_is_free(const Grid& grid, std::span<const Vec2> path, bool allow_squeeze, std::string* why) {
  const detail::Occupancy occ(grid, allow_squeeze);
  const double p = grid.cell_size();
  for (std::size_t i = 0; i + 1 < path.size() || (path.size() == 1 && i == 0); ++i) {
    const Vec2& a = path[i];
    const Vec2& b = path.size() == 1 ? path[0] : path[i + 1];
    if (!segment_free(occ, {a.x() / p, a.y() / p}, {b.x() / p, b.y() / p})) {
      if (why) *why = "leg " + std::to_string(i) + " " + fmt_point(a) + " -> " + fmt_point(b) + " is not obstacle-free";
      return false;
    }
    if (path.size() == 1) break;
  }
  return true;
}

std::optional<Vec2> free_centre_near(const Planner& pl, const Vec2& q) {
  const Grid& g = pl.search_grid();
  const double p = g.cell_size();
  const int cx = static_cast<int>(std::floor(q.x() / p)), cy = static_cast<int>(std::floor(q.y() / p));
  std::optional<Vec2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int y = cy - 2; y <= cy + 2; ++y)
    for (int x = cx - 2; x <= cx + 2; ++x) {
      if (!g.inside(x, y) || g.blocked(x, y)) continue;
      const Vec2 c((x + 0.5) * p, (y + 0.5) * p);
      const double dist = (c - q).norm();
      if (dist >= best_d) continue;
      const Vec2 seg[2] = {q, c};
      if (!path_is_free(pl.grid(), seg, pl.def().allow_squeeze)) continue;
      best = c;
      best_d = dist;
    }
  return best;
}


}  // namespace autodrone::planner
