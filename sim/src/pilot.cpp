// Room: pilot (see pilot.hpp).
#include "pilot.hpp"

#include "airspace.hpp"
#include "energy.hpp"
#include "events.hpp"
#include "fleet.hpp"
#include "flight.hpp"
#include "perception.hpp"
#include "movers.hpp"
#include "traffic.hpp"

#include "autodrone/planner/plane.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <new>
#include <numbers>
#include <optional>

namespace autodrone::sim {
namespace {

constexpr int kMaxWaits = 30;  // waits for movers in a row; then take the way round
constexpr int kMaxForgottenTries = 20;  // legs of a journey planned with old blockages forgotten

// A query whose wall time counts toward the planner's figures and the leg's
// cost. An endpoint the planner refuses only for its whole-cell inflation is
// moved to the free cell centre next to it (free_centre_near): the start is
// kept as the path's first point (the drone flies out from where it is), a
// destination is replaced by the centre (a stop where the next plan can start).
planner::PlanResult timed_plan(State& st, planner::Planner& pl, const Vec2& a, const Vec2& b) {
  const auto t0 = std::chrono::steady_clock::now();
  Vec2 from = a, to = b;  // the endpoints planned, after any move
  planner::PlanResult r = plan_or_throw(pl, from, to);
  for (int fix = 0; fix < 2 && r.status == planner::Status::invalid_endpoint; ++fix) {
    const bool start = r.bad_endpoint == planner::Endpoint::start;
    const std::optional<Vec2> c = planner::free_centre_near(pl, start ? from : to);
    if (!c) break;
    (start ? from : to) = *c;
    planner::PlanResult again = plan_or_throw(pl, from, to);
    if (again.status == planner::Status::invalid_endpoint && again.bad_endpoint == r.bad_endpoint) break;
    r = std::move(again);
  }
  if (r.found() && from != a) {
    r.length += (from - a).norm();
    r.waypoints.insert(r.waypoints.begin(), a);
    r.headings_deg.insert(r.headings_deg.begin(), planner::heading_deg(a, from));
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  st.planner_clock.add(us);
  st.planner_clock.leg_us += us;
  return r;
}

planner::PlannerDef window_planner_def(const ScenarioDef& sc) {
  planner::PlannerDef def;
  def.clearance_m = sc.drone.radius + sc.clearance;
  return def;
}

// A layer d may take at this stop: its own, or one it is not stuck on where
// no other drone holds here, and no moving obstacle crosses the column the
// change of altitude climbs or descends through while it does.
bool layer_open(const ScenarioDef& sc, const State& st, const Drone& d, std::size_t layer) {
  if (!can_start(sc, st, d, sc.layers[layer])) return false;
  // A drop point above the ground (a roof's pad) is come down to, never up
  // to: with it in sight, the layers below it are not taken.
  if (d.outbound && sc.layers[layer] < pad_altitude(sc, st, d) && (d.goal - d.view.position).norm() <= sc.perception_radius) return false;
  if (sc.layers[layer] == d.view.altitude || !sc.avoidance) return true;
  const double dz = sc.layers[layer] - d.view.altitude;
  const double change_s = altitude_change_seconds(sc, dz);
  const double lo = std::min(sc.layers[layer], d.view.altitude), hi = std::max(sc.layers[layer], d.view.altitude);
  // Every layer it passes on the way, the new one included, must be free here.
  for (std::size_t k = 0; k < sc.layers.size(); ++k)
    if (sc.layers[k] >= lo && sc.layers[k] <= hi && sc.layers[k] != d.view.altitude && layer_taken_here(sc, st, d, k)) return false;
  return column_clear(sc, st, d, change_s, lo);
}

// Flies `plan` from here (a plane leg at once; a level one after any change
// to `layer`'s altitude), counting the planner time since clock_at_start.
void start_leg(const ScenarioDef& sc, State& st, Drone& d, LegPlan plan, int layer, double clock_at_start);

LegPlan failed(std::uint32_t bits, std::string planner_reason = {}) {
  LegPlan p;
  p.status = {LegStatus::failure | bits, std::move(planner_reason)};
  return p;
}

}  // namespace

std::string LegStatus::reason() const {
  if (has(invalid_start) || has(invalid_endpoint)) return planner_reason;
  if (has(no_route)) return "no path to the goal through what it has perceived";
  if (has(movers_block)) return "movers block the way out of the window";
  if (has(no_window_exit)) return "no path out of the perceived window";
  return {};
}

LegPlan greedy_leg(const ScenarioDef& sc, State& st, const Drone& d, double altitude) {
  const Window w = perceive(sc, st, d, altitude, sc.avoidance);
  planner::Planner pl(w.grid, window_planner_def(sc));
  const Vec2 s = d.view.position - w.origin;
  const double R = sc.perception_radius, p = w.grid.cell_size();
  auto to_world = [&](std::vector<Vec2> pts) {
    for (Vec2& q : pts) q += w.origin;
    return pts;
  };
  if ((d.goal - d.view.position).norm() <= R - 2 * p) {
    const planner::PlanResult r = timed_plan(st, pl, s, d.goal - w.origin);
    if (r.found()) {
      LegPlan out;
      out.status.bits = LegStatus::success | LegStatus::to_goal;
      out.waypoints = to_world(r.waypoints);
      return out;
    }
    if (r.status == planner::Status::invalid_endpoint && r.bad_endpoint == planner::Endpoint::start)
      return failed(LegStatus::invalid_start, r.reason);
  }
  // Candidate stops: the middle of every run of free cells (after clearance
  // inflation) on a ring just inside the window, so that every corridor
  // leaving the window offers one. A candidate near an earlier stop of the
  // journey pays a penalty of twice the radius: the drone prefers new ground
  // but can still back out of a dead end.
  struct Candidate {
    Vec2 at;
    double bound;   // lower bound of its score
    double penalty;
  };
  std::vector<Candidate> cands;
  const planner::Grid& free_grid = pl.search_grid();
  const double ring = R - 2.5 * p;
  const int samples = std::max(64, static_cast<int>(std::ceil(2 * std::numbers::pi * ring / (0.5 * p))));
  auto free_at = [&](const Vec2& q) {
    const Vec2 l = q - w.origin;
    const int cx = static_cast<int>(std::floor(l.x() / p)), cy = static_cast<int>(std::floor(l.y() / p));
    return free_grid.inside(cx, cy) && !free_grid.blocked(cx, cy);
  };
  auto point_at = [&](int k) -> Vec2 {  // a Vec2, not an Eigen expression of temporaries
    const double a = 2 * std::numbers::pi * k / samples;
    return d.view.position + ring * Vec2(std::cos(a), std::sin(a));
  };
  int start = 0;  // begin the sweep at a blocked sample so that runs do not wrap
  while (start < samples && free_at(point_at(start))) ++start;
  auto add = [&](int from, int to) {  // samples [from, to) form a free run
    const Vec2 c = point_at((from + to - 1) / 2);
    const Vec2 l = c - w.origin;
    const Vec2 snapped = w.origin + Vec2((std::floor(l.x() / p) + 0.5) * p, (std::floor(l.y() / p) + 0.5) * p);
    double penalty = 0;
    for (const Vec2& stop : d.stops)
      if ((stop - snapped).norm() < R / 3) penalty += 2 * R;
    cands.push_back({snapped, (snapped - d.view.position).norm() + (d.goal - snapped).norm() + penalty, penalty});
  };
  if (start == samples) {
    for (int k = 0; k < samples; k += samples / 16) add(k, k + 1);  // nothing blocks the ring: a few evenly
  } else {
    int run = -1;
    for (int i = 1; i <= samples; ++i) {
      const int k = (start + i) % samples;
      const bool f = i < samples && free_at(point_at(k));
      if (f && run < 0) run = start + i;
      if (!f && run >= 0) { add(run, start + i); run = -1; }
    }
  }
  std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.bound < b.bound; });
  double best = std::numeric_limits<double>::infinity();
  std::vector<Vec2> best_path;
  for (const Candidate& c : cands) {
    if (c.bound >= best) break;  // no later candidate can do better
    const planner::PlanResult r = timed_plan(st, pl, s, c.at - w.origin);
    if (!r.found()) continue;
    const double score = r.length + (d.goal - c.at).norm() + c.penalty;
    if (score < best) { best = score; best_path = r.waypoints; }
  }
  if (best_path.empty()) return failed(LegStatus::no_window_exit);
  LegPlan out;
  out.status.bits = LegStatus::success;
  out.waypoints = to_world(best_path);
  return out;
}

bool must_turn_back(const ScenarioDef& sc, State& st, Drone& d) {
  const Vec2 home = sc.bases[static_cast<std::size_t>(d.view.base)].position;
  // Plenty left even for three times the straight ways: no need to plan.
  const double generous = generous_mission_wh(sc, (d.goal - d.view.position).norm(), (home - d.goal).norm(), mass(sc, d));
  if (d.view.battery_wh >= generous + sc.drone.reserve * sc.drone.battery_wh) return false;
  planner::Planner& mem = memory(sc, st, d, static_cast<std::size_t>(d.layer));
  const planner::PlanResult out = timed_plan(st, mem, d.view.position, d.goal);
  const double out_m = out.found() ? out.length : (d.goal - d.view.position).norm();
  // The way back is bounded by the way known to be free: retracing the way
  // out and the way flown so far (then on to the base, if it changed). A
  // way home through the memory could be shorter, but the memory takes what
  // it has not seen as free, so it may not exist. Checked at every stop,
  // this bound keeps the retrace home affordable the whole way.
  const double back_m = out_m + d.flown + (home - d.origin).norm();
  const double need = rest_of_mission_wh(sc, out_m, back_m, mass(sc, d), d.view.altitude);
  return d.view.battery_wh < need + sc.drone.reserve * sc.drone.battery_wh;
}

void turn_back(const ScenarioDef& sc, State& st, Drone& d, const std::string& why) {
  reject_assigned(st, d, "aborted: " + why);
  head_home(sc, d);
  d.retrace = true;  // home by the way it came: it knows that way is free
}

void head_home(const ScenarioDef& sc, Drone& d) {
  d.outbound = false;
  d.return_from = d.view.position;
  d.goal = sc.bases[static_cast<std::size_t>(d.view.base)].position;
  d.stops.clear();
  d.flown = 0;
  d.replans = 0;
  d.waits = 0;
  d.retrace = false;
  d.forgotten_tries = 0;
}

namespace {

// The route through the memory of `layer` to the goal, and where it leaves the window.
struct RouteExit {
  bool found = false;
  double route_m = std::numeric_limits<double>::infinity();  // the whole route's length
  Vec2 exit{0, 0};     // where it leaves the window (a little inside its edge), or the goal
  bool to_goal = true; // the goal is in the window on the route
  double prefix = 0;   // the route's length up to the exit
};

RouteExit route_exit(const ScenarioDef& sc, State& st, Drone& d, std::size_t layer) {
  RouteExit out;
  planner::PlanResult route = timed_plan(st, memory(sc, st, d, layer), d.view.position, d.goal);
  if (route.status == planner::Status::unreachable && d.forgotten_tries < kMaxForgottenTries) {
    // The memory can be wrong: what it saw blocked may be gone (a street
    // reopened, an area lifted). When no way through it exists, the
    // blockages it has not seen lately are tried again: it plans as if they
    // were gone and perceives them on the way.
    const double before = st.now - sc.memory_forget_after;
    if (perceived(sc, st, d, layer).has_blockages_seen_before(before)) {
      route = timed_plan(st, memory(sc, st, d, layer, before), d.view.position, d.goal);
      if (route.found()) ++d.forgotten_tries;
    }
  }
  if (!route.found()) return out;
  out.found = true;
  out.route_m = route.length;
  // Where the route leaves the window (a little inside its edge).
  const double q = st.truth.cell_size() / st.refine, R = sc.perception_radius;
  const double rho = std::max(q, R - (sc.drone.radius + sc.clearance) - 3 * q);
  const Vec2 c = d.view.position;
  Vec2& exit = out.exit;
  exit = d.goal;
  bool& to_goal = out.to_goal;
  double& prefix = out.prefix;
  for (std::size_t i = 0; i + 1 < route.waypoints.size(); ++i) {
    const Vec2 a = route.waypoints[i], b = route.waypoints[i + 1];
    if ((b - c).norm() <= rho) { prefix += (b - a).norm(); continue; }
    // First crossing of |a + t (b - a) - c| = rho with t in [0, 1]; a is inside.
    const Vec2 u = b - a, f = a - c;
    const double A = u.squaredNorm(), B = 2 * f.dot(u), C = f.squaredNorm() - rho * rho;
    const double t = A > 0 ? (-B + std::sqrt(std::max(0.0, B * B - 4 * A * C))) / (2 * A) : 0;
    exit = a + std::clamp(t, 0.0, 1.0) * u;
    prefix += (exit - a).norm();
    to_goal = false;
    break;
  }
  return out;
}

}  // namespace

LegPlan leg_toward_goal(const ScenarioDef& sc, State& st, Drone& d, std::size_t layer) {
  const RouteExit ex = route_exit(sc, st, d, layer);
  if (!ex.found) {
    LegPlan out = failed(LegStatus::no_route);
    out.route_m = std::numeric_limits<double>::infinity();
    return out;
  }
  const Vec2 exit = ex.exit;
  const bool to_goal = ex.to_goal;
  const double prefix = ex.prefix, q = st.truth.cell_size() / st.refine;
  const Window w = perceive(sc, st, d, sc.layers[layer], sc.avoidance);
  planner::Planner pl(w.grid, window_planner_def(sc));
  planner::PlanResult leg = timed_plan(st, pl, d.view.position - w.origin, exit - w.origin);
  for (Vec2& v : leg.waypoints) v += w.origin;
  // Without the movers the leg would be the route's own prefix (a part of a
  // shortest path is shortest, and inside the window the memory is what was
  // just perceived), so the comparison needs no second plan.
  const std::uint32_t movers_only = !leg.found() || leg.length > 1.2 * prefix + 2 * q ? LegStatus::movers_only : 0u;
  LegPlan out;
  out.route_m = ex.route_m;
  if (!leg.found()) {
    out.status.bits = LegStatus::failure | movers_only;
    if (leg.status == planner::Status::invalid_endpoint) {
      out.status.bits |= LegStatus::invalid_endpoint;
      out.status.planner_reason = leg.reason;
    } else {
      out.status.bits |= LegStatus::movers_block;
    }
    return out;
  }
  out.status.bits = LegStatus::success | movers_only | (to_goal ? LegStatus::to_goal : 0u);
  out.waypoints = std::move(leg.waypoints);
  return out;
}

LegPlan plane_leg(const ScenarioDef& sc, State& st, Drone& d) {
  // The stop comes from the memory of the layer nearest the drone, or of the
  // lowest one above the goal's pad if that is higher (below it, the goal is inside its building).
  // And never one on which the drone itself stands inside a building (hovering over a roof's pad).
  const auto layer = static_cast<std::size_t>(std::max({nearest_layer(sc, d.view.altitude), layer_above(sc, pad_altitude(sc, st, d)),
                                                        layer_above(sc, roof_at(st, d.view.position))}));
  const RouteExit ex = route_exit(sc, st, d, layer);
  if (!ex.found) {
    LegPlan out = failed(LegStatus::no_route);
    out.route_m = std::numeric_limits<double>::infinity();
    return out;
  }
  const double z_goal = approach_altitude(sc, pad_altitude(sc, st, d));
  const double share = ex.to_goal ? 1.0 : std::min(1.0, ex.prefix / std::max(ex.route_m, 1e-9));
  const double R = sc.perception_radius, keep = sc.drone.radius + sc.clearance;
  const Vec2 c = d.view.position;
  const double up = sc.drone.climb_rate / sc.drone.cruise_speed, down = sc.drone.descent_rate / sc.drone.cruise_speed;
  // A stop's altitude: its share of the way to the goal's approach altitude,
  // as far as the climb or descent rate allows over the leg (nine tenths of
  // it, for the way round obstacles).
  const double across = (ex.exit - c).norm(), along = (z_goal - d.view.altitude) * share;
  const double dz = ex.to_goal ? along : std::clamp(along, -0.9 * down * across, 0.9 * up * across);
  planner::PlanesQuery q;
  q.from = {c.x(), c.y(), d.view.altitude};
  q.to = {ex.exit.x(), ex.exit.y(), d.view.altitude + dz};
  q.nudge_start = true;
  q.nudge_destination = !ex.to_goal;
  q.max_angle_deg = sc.planes.max_angle_deg;
  q.step_deg = sc.planes.step_deg;
  q.cut.cell_m = st.truth.cell_size() / st.refine;
  q.cut.floor_m = sc.planes.floor;
  q.cut.ceiling_m = sc.planes.ceiling;
  q.cut.vertical_clearance_m = keep;
  q.cut.xy_min = (c - Vec2(R, R)).cwiseMax(Vec2(0, 0));
  q.cut.xy_max = (c + Vec2(R, R)).cwiseMin(Vec2(st.truth.width_m(), st.truth.height_m()));
  q.cut.disc_centre = c;
  q.cut.disc_radius_m = R;
  q.clearance_m = keep;
  q.max_climb_slope = up;
  q.max_descent_slope = down;
  // The moving obstacles where they will be while the drone flies the leg
  // (sampled every second along their routes, grown by a metre), as in the window.
  const double horizon = 1.5 * R / sc.drone.cruise_speed + 2.0;
  for (const Moving& m : st.moving) {
    if ((m.pos - c).norm() > R + m.def.speed * horizon + std::hypot(m.def.width, m.def.depth)) continue;
    const double hx = m.def.width / 2 + 1.0, hy = m.def.depth / 2 + 1.0;
    for (double t = 0; t <= horizon + 1e-9; t += 1.0) {
      const Vec2 at = route_position_after(m, t);
      q.cut.extra.push_back({{{at.x() - hx, at.y() - hy}, {at.x() + hx, at.y() - hy}, {at.x() + hx, at.y() + hy}, {at.x() - hx, at.y() + hy}}, m.def.height});
    }
  }
  // Other drones where their shared legs take them, stamped every 0.5 s as
  // perception stamps them, between their lowest and highest altitudes on
  // the way (plus the vertical separation). Not round the drone itself: it
  // can always start; what happens there is for the hover and in-flight checks.
  q.cut.keep_free_centre = q.from;
  q.cut.keep_free_radius_m = 2 * keep + 2 * q.cut.cell_m;
  if (sc.avoidance) {
    for_each_drone_near(st, c, R + sc.drone.cruise_speed * horizon, [&](const Drone& o) {
      if (o.view.id == d.view.id || !active(o.view.phase) || o.view.altitude <= 0) return;
      double lo = o.view.altitude, hi = o.view.altitude;
      if (vertical(o.view.phase)) lo = std::min(lo, o.z_target), hi = std::max(hi, o.z_target);
      if (o.view.phase == Phase::cruise)
        for (std::size_t k = o.next_index; k < o.waypoint_z.size(); ++k) lo = std::min(lo, o.waypoint_z[k]), hi = std::max(hi, o.waypoint_z[k]);
      const double v = o.view.velocity.norm(), step = 0.5, pad = 0.5 * step * std::max(v, sc.drone.cruise_speed);
      for (double t = 0;; t += step) {
        const double tt = std::min(t, horizon);
        const Vec2 at = drone_position_after(sc, o, tt);
        const double half = sc.drone.radius + 1.0 + q.cut.cell_m / 2 + pad + std::min(5.0, 0.05 * v * tt);
        q.cut.extra.push_back({{{at.x() - half, at.y() - half}, {at.x() + half, at.y() - half}, {at.x() + half, at.y() + half}, {at.x() - half, at.y() + half}},
                                 hi + sc.vertical_separation, lo - sc.vertical_separation});
        if (tt >= horizon || o.view.phase != Phase::cruise) break;
      }
    });
  }
  const auto t0 = std::chrono::steady_clock::now();
  planner::PlanesResult r = planner::plan_on_planes(st.truth, q, window_planner_def(sc));
  if (r.status == planner::Status::out_of_memory) throw std::bad_alloc();  // as plan_or_throw
  if (!r.found() && !ex.to_goal && std::abs(q.to.z() - sc.layers[layer]) > 1e-9) {
    // The stop may lie over something taller than the altitude on the way:
    // on the layer whose memory chose it, it is known clear.
    q.to.z() = sc.layers[layer];
    r = planner::plan_on_planes(st.truth, q, window_planner_def(sc));
    if (r.status == planner::Status::out_of_memory) throw std::bad_alloc();
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  st.planner_clock.add(us);
  st.planner_clock.leg_us += us;
  if (!r.found()) {
    LegPlan out = failed(LegStatus::invalid_endpoint, r.reason);
    out.route_m = ex.route_m;
    return out;
  }
  LegPlan out;
  out.status.bits = LegStatus::success | (ex.to_goal ? LegStatus::to_goal : 0u);
  out.route_m = ex.route_m;
  for (const planner::Vec3& w : r.waypoints) {
    out.waypoints.emplace_back(w.x(), w.y());
    out.z.push_back(w.z());
  }
  return out;
}

LegPlan leg_back_along_trail(const ScenarioDef& sc, State& st, Drone& d) {
  note_on_trail(d, d.view.position);
  const double q = st.truth.cell_size() / st.refine, R = sc.perception_radius;
  const double rho = std::max(q, R - (sc.drone.radius + sc.clearance) - 3 * q);
  // The earliest point of the trail that the trail reaches from here without
  // leaving the window (the way there is known free and perceived now), and
  // on along the flown segment before it to the window's edge.
  const Vec2 c = d.view.position;
  std::size_t k = d.trail.size() - 1;
  while (k > 0 && (d.trail[k - 1] - c).norm() <= rho) --k;
  Vec2 target = d.trail[k];
  if (k > 0) {
    // First crossing of |b + t (a - b) - c| = rho with t in [0, 1]; b is inside.
    const Vec2 a = d.trail[k - 1], b = d.trail[k], u = a - b, f = b - c;
    const double A = u.squaredNorm(), B = 2 * f.dot(u), C = f.squaredNorm() - rho * rho;
    const double t = A > 0 ? std::clamp((-B + std::sqrt(std::max(0.0, B * B - 4 * A * C))) / (2 * A), 0.0, 1.0) : 0.0;
    target = b + t * u;
  }
  const Window w = perceive(sc, st, d, sc.layers[static_cast<std::size_t>(d.layer)], sc.avoidance);
  planner::Planner pl(w.grid, window_planner_def(sc));
  planner::PlanResult leg = timed_plan(st, pl, c - w.origin, target - w.origin);
  if (!leg.found()) {
    // Free when flown: only movers can be in the way (or an obstacle added since).
    LegPlan out = failed(LegStatus::movers_only | LegStatus::movers_block);
    out.route_m = std::numeric_limits<double>::infinity();
    return out;
  }
  for (Vec2& v : leg.waypoints) v += w.origin;
  d.trail.resize(k + 1);  // flying back to the target on the segment before trail[k]: what lies beyond it is behind
  d.trail[k] = target;
  LegPlan out;
  out.status.bits = LegStatus::success | (k == 0 ? LegStatus::to_goal : 0u);
  out.waypoints = std::move(leg.waypoints);
  double left = 0;
  for (std::size_t i = 1; i <= k; ++i) left += (d.trail[i] - d.trail[i - 1]).norm();
  out.route_m = leg.length + left;
  return out;
}

double wait_seconds(const ScenarioDef& sc, const Drone& d) { return sc.perception_time * (1.0 + std::min(d.waits, 12) / 4.0); }

void perceive_and_plan(const ScenarioDef& sc, State& st, Drone& d) {
  // A mover about to reach it comes first: the planner keeps the drone's own
  // surroundings open (it must be able to start), so it would not steer clear.
  if (sc.avoidance && st.physics.drone_enabled(d.view.id) && hover_threatened(sc, st, d) && evade(sc, st, d)) return;
  const double clock_at_start = st.planner_clock.leg_us;
  note_on_trail(d, d.view.position);
  if (d.outbound && must_turn_back(sc, st, d)) turn_back(sc, st, d, "battery low: returning to base");
  const std::vector<int> counts = remember(sc, st, d);
  int layer = d.layer;
  const double cell = st.truth.cell_size() / st.refine;
  if (sc.layer_choice == LayerChoice::planes && !d.retrace && (d.goal - d.view.position).norm() > 0.01) {
    // The paper's alternative: the shortest of the rotated planes, flown with
    // z changing along the leg. None feasible here: a layer, as below.
    LegPlan on_plane = plane_leg(sc, st, d);
    if (on_plane.status.succeeded()) {
      start_leg(sc, st, d, std::move(on_plane), nearest_layer(sc, d.view.altitude), clock_at_start);
      return;
    }
    emit(st, EventType::replanned, d.view.id, d.view.order, "no plane holds a feasible leg: changing to a layer (" + on_plane.status.reason() + ")", d.view.position);
  }
  if (sc.layer_choice != LayerChoice::shortest) {
    // The paper's heuristic: the altitude whose window has the fewest obstacle
    // cells, a change of altitude counted as the cells of flight its energy buys.
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < sc.layers.size(); ++k) {
      if (!layer_open(sc, st, d, k)) continue;  // stuck there, or another drone is there
      const double score = counts[k] + altitude_change_m(sc, mass(sc, d), sc.layers[k] - d.view.altitude) / cell;
      if (score < best) { best = score; layer = static_cast<int>(k); }
    }
  } else {
    // The alternative: the shortest way on every layer, the change of altitude counted as flight.
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < sc.layers.size(); ++k) {
      if (!layer_open(sc, st, d, k)) continue;
      const planner::PlanResult r = timed_plan(st, memory(sc, st, d, k), d.view.position, d.goal);
      if (!r.found()) continue;
      const double len = r.length + altitude_change_m(sc, mass(sc, d), sc.layers[k] - d.view.altitude);
      if (len < best) { best = len; layer = static_cast<int>(k); }
    }
  }
  if (sc.layers[static_cast<std::size_t>(layer)] != d.view.altitude && !layer_open(sc, st, d, static_cast<std::size_t>(layer))) {
    // Off the layers (a plane leg ended here) and no layer open: a change of
    // altitude now would meet a mover or a drone in the column. Hover and look again.
    ++d.waits;
    emit(st, EventType::replanned, d.view.id, d.view.order, "waiting for the column to clear before changing to a layer", d.view.position);
    start_phase(st, d, Phase::perceive, wait_seconds(sc, d));
    return;
  }
  // What the plans so far say: the leg, whether only movers are in its way
  // (kept from the last plan that found a route), and the last failure's reason.
  LegPlan plan;
  bool static_ok = false;
  std::string why;
  auto take = [&](LegPlan p) {
    if (!p.status.has(LegStatus::no_route)) static_ok = p.status.has(LegStatus::movers_only);
    if (!p.status.succeeded()) why = p.status.reason();
    plan = std::move(p);
  };
  // A drone going home by the way it came flies on the highest layer of its
  // journey: every part of the way was flown at or below it, where at least
  // as many obstacles stand, so all of it is free there.
  auto leg = [&]() -> LegPlan {
    if (!d.retrace) return leg_toward_goal(sc, st, d, static_cast<std::size_t>(layer));
    if (layer != d.highest_layer) {
      if (!layer_open(sc, st, d, static_cast<std::size_t>(d.highest_layer))) return failed(LegStatus::movers_only | LegStatus::movers_block);
      layer = d.highest_layer;
    }
    return leg_back_along_trail(sc, st, d);
  };
  take(leg());
  if (!plan.status.succeeded() && !d.outbound && !d.retrace && plan.status.has(LegStatus::no_route)) {
    // No way home through the memory (what it saw blocked, taken as still
    // there): the way it came is known free.
    d.retrace = true;
    take(leg());
  }
  double here = plan.route_m;  // the way round the static world on the chosen layer, m
  if (!plan.status.succeeded() && d.outbound && plan.status.has(LegStatus::no_route)) {
    // The destination turned out unreachable: give it up (back to the book,
    // which knows more than this drone's memory) and go home by the way it came.
    return_assigned(sc, st, d, "destination unreachable as perceived");
    turn_back(sc, st, d, "destination unreachable as perceived");
    take(leg());
    here = plan.route_m;
  }
  if (sc.avoidance && static_ok && d.outbound && (d.goal - d.view.position).norm() <= sc.perception_radius) {
    // Movers are in the way, the destination in sight: if no gap ever opens
    // over it for the way down and up, waiting for one is pointless.
    const double alt = sc.layers[static_cast<std::size_t>(layer)], a = sc.drone.acceleration;
    const double vertical = vertical_seconds(alt, sc.drone.descent_rate, a) + kDeliverSeconds + vertical_seconds(alt, sc.drone.climb_rate, a);
    if (!column_clear_from(sc, st, d.goal, vertical, kColumnLookahead)) {
      turn_back(sc, st, d, "the way down to the destination is never clear of moving obstacles");
      take(leg());
      here = plan.route_m;
    }
  }
  if (static_ok && sc.layers.size() > 1 && !d.retrace) {
    // Movers block this layer's way (other drones, mostly: traffic gathers on
    // the layer the heuristic prefers). Another layer may be clear here: a
    // climb or descent of some seconds beats hovering in a jam, and drones
    // waiting for each other on one layer never clear it. Layers in the
    // heuristic's order. One whose way round the static world, with the
    // climb counted as flight (as the layer alternative does), is longer by
    // more than the waiting so far and the next wait would cover is no
    // better than waiting.
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < sc.layers.size(); ++k)
      if (static_cast<int>(k) != layer && layer_open(sc, st, d, k)) order.push_back(k);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return counts[a] < counts[b]; });
    for (std::size_t k : order) {
      const double climb_m = altitude_change_m(sc, mass(sc, d), sc.layers[k] - d.view.altitude);
      const double waiting_m = sc.drone.cruise_speed * wait_seconds(sc, d) * (d.waits + 1);
      LegPlan other = leg_toward_goal(sc, st, d, k);
      if (!other.status.succeeded() || other.status.has(LegStatus::movers_only) || !(other.route_m + climb_m <= 1.2 * here + waiting_m)) continue;
      plan = std::move(other);
      static_ok = false;
      layer = static_cast<int>(k);
      emit(st, EventType::replanned, d.view.id, d.view.order, "changing layer: movers block the way on this one", d.view.position);
      break;
    }
  }
  // On the way home into its reserve, it no longer waits for movers: a longer way round beats hovering the battery down.
  const bool low = !d.outbound && d.view.battery_wh < sc.drone.reserve * sc.drone.battery_wh;
  if (static_ok && d.waits < kMaxWaits && !(low && plan.status.succeeded())) {
    // Blocked, or sent far round, only by where movers may be: hover and
    // look again rather than wander off.
    ++d.waits;
    emit(st, EventType::replanned, d.view.id, d.view.order, "waiting for a moving obstacle", d.view.position);
    start_phase(st, d, Phase::perceive, wait_seconds(sc, d));
    return;
  }
  if (!plan.status.succeeded()) {
    // Still blocked after waiting: take the best greedy stop on the window's edge.
    LegPlan greedy = greedy_leg(sc, st, d, sc.layers[static_cast<std::size_t>(layer)]);
    if (!greedy.status.succeeded() && static_ok) {
      // Only movers (other drones, moving obstacles) are in the way, and
      // they move on: keep hovering rather than give the drone up. On the
      // way out it gives the order up after a long wait (the way home is
      // then planned afresh, as any other).
      if (d.outbound && ++d.waits > 4 * kMaxWaits) {
        turn_back(sc, st, d, "way blocked by traffic");
        d.waits = 0;
      } else {
        emit(st, EventType::replanned, d.view.id, d.view.order, "waiting for a moving obstacle", d.view.position);
      }
      start_phase(st, d, Phase::perceive, wait_seconds(sc, d));
      return;
    }
    if (!greedy.status.succeeded()) { fail(st, d, why.empty() ? greedy.status.reason() : why); return; }
    plan = std::move(greedy);
  }
  start_leg(sc, st, d, std::move(plan), layer, clock_at_start);
}

namespace {

void start_leg(const ScenarioDef& sc, State& st, Drone& d, LegPlan plan, int layer, double clock_at_start) {
  ++st.layer_choices[static_cast<std::size_t>(layer)];
  d.highest_layer = std::max(d.highest_layer, layer);
  for (double z : plan.z) d.highest_layer = std::max(d.highest_layer, layer_above(sc, z - 1e-3));
  ++d.replans;
  d.right_of_way = d.waits > 0;  // planned through the waiting drones it goes before
  d.waits = 0;
  d.final_leg = plan.status.has(LegStatus::to_goal);
  d.waypoints = std::move(plan.waypoints);
  d.waypoint_z = std::move(plan.z);
  d.plan_us = st.planner_clock.leg_us - clock_at_start;
  d.plan_map = st.map_version;
  ++d.plan_version;
  d.next_index = 1;
  emit(st, EventType::replanned, d.view.id, d.view.order, d.final_leg ? "to goal" : "to stop", d.waypoints.back());
  if (!d.waypoint_z.empty()) {
    // A plane leg starts where the drone is, at its altitude.
    d.layer = layer;
    start_phase(st, d, Phase::cruise, 0);
    return;
  }
  const double z = sc.layers[static_cast<std::size_t>(layer)];
  if (z != d.view.altitude) {
    // The paper's rule: altitude changes only at a stop. It climbs or
    // descends there, then flies the leg planned for the new layer.
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f m -> %.1f m", d.view.altitude, z);
    emit(st, EventType::altitude_changed, d.view.id, d.view.order, buf, d.view.position);
    d.layer_before = d.layer;
    d.change_reverted = false;
    d.column_held_since = -1;
    d.layer = layer;
    start_vertical(st, d, Phase::change_layer, z);
    return;
  }
  set_layer(sc, st, d, layer);
  start_phase(st, d, Phase::cruise, 0);
}

}  // namespace

}  // namespace autodrone::sim
