// The world: World's facade over the constant scenario and the mutable state,
// and the fixed step that runs the rooms in order. What each room owns is said
// at the top of its header (docs/simulation.md has the map of the house).
#include "autodrone/sim/world.hpp"

#include "airspace.hpp"
#include "energy.hpp"
#include "events.hpp"
#include "fleet.hpp"
#include "flight.hpp"
#include "metrics.hpp"
#include "movers.hpp"
#include "pilot.hpp"
#include "state.hpp"
#include "traffic.hpp"

#include <cmath>

namespace autodrone::sim {
namespace {

// Indexes the airborne drones and marks those over a base.
void index_airborne(const ScenarioDef& sc, State& st) {
  st.index.rebuild(
      st.drones.size(), [&](std::size_t i) { return active(st.drones[i].view.phase); }, [&](std::size_t i) { return st.drones[i].view.position; });
  mark_over_base(sc, st);
}

// One drone's share of a step: the look-ahead checks (every 0.1 s, staggered
// by drone id), braking, giving way and flying while it cruises, a step of
// vertical flight, or the end of a timed phase. With `traffic: none` the
// drone flies its plans blind.
void step_drone(const ScenarioDef& sc, State& st, Drone& d, bool check) {
  const Phase ph = d.view.phase;
  check = check && sc.avoidance;
  if (ph == Phase::cruise && d.braking) {
    // Braking along its leg for a threat ahead; stopped, it looks again.
    d.speed_cap = 0;
    fly(sc, st, d);
    const Vec2f v = st.physics.drone_velocity(d.view.id);
    if (d.view.phase == Phase::cruise && v.x == 0 && v.y == 0) {
      d.braking = false;
      start_phase(st, d, Phase::perceive, d.ahead_streak >= 3 ? wait_seconds(sc, d) : 0.0);
    }
    if (d.view.phase != Phase::cruise) d.braking = false;
  } else if (ph == Phase::cruise && d.holding_for_pad && check && hover_threatened(sc, st, d) && evade(sc, st, d)) {
    // Hovering for the pad, it is a hovering drone: out of a mover's way.
    d.holding_for_pad = false;
  } else if (ph == Phase::cruise && !d.evading && check && threatened(sc, st, d)) {
    emit(st, EventType::replanned, d.view.id, d.view.order, "moving obstacle ahead", d.view.position);
    // It brakes along its leg and replans once stopped, at once unless the
    // last few plans met the same threat straight away (the planner keeps the
    // drone's surroundings open, so it can plan through a mover close by):
    // then it hovers and looks later. Braking would leave it in the mover's
    // way: it escapes instead, if it can.
    d.ahead_streak = st.now - d.last_ahead < 0.5 + sc.drone.cruise_speed / brake_decel(sc) ? d.ahead_streak + 1 : 1;
    d.last_ahead = st.now;
    if (braking_meets_mover(sc, st, d) && evade(sc, st, d, "evading a moving obstacle ahead")) return;
    d.braking = true;
    d.speed_cap = 0;
    fly(sc, st, d);
  } else if (ph == Phase::cruise) {
    // Re-checked every step while giving way, so that it goes on as soon as it may.
    if (sc.avoidance && (check || std::isfinite(d.speed_cap))) give_way(sc, st, d);
    if (d.speed_cap > 0) d.held_since = -1;
    else if (d.held_since < 0) d.held_since = st.now;
    // Stopped for others for long: they may be waiting for it in turn
    // (each in the other's way). It steps aside and plans afresh.
    if (d.held_since >= 0 && st.now - d.held_since > kMaxHoldSeconds && evade(sc, st, d, "evading: held up by traffic")) {
      d.held_since = -1;
      return;
    }
    fly(sc, st, d);
  } else if (ph == Phase::perceive && st.physics.drone_enabled(d.view.id) && check && hover_threatened(sc, st, d) && evade(sc, st, d)) {
    // moved out of the way; it perceives again where it stops
  } else if (vertical(ph)) {
    if (climb_step(sc, st, d) && st.now + 1e-9 >= d.phase_until) timed_phase_done(sc, st, d);
  } else if (active(ph) && st.now + 1e-9 >= d.phase_until) {
    timed_phase_done(sc, st, d);
  }
}

// After physics: each drone's view from its body, its flown distance, its battery.
void read_back(const ScenarioDef& sc, State& st) {
  for (Drone& d : st.drones) {
    if (st.physics.drone_enabled(d.view.id)) {
      const Vec2f p = st.physics.drone_position(d.view.id), v = st.physics.drone_velocity(d.view.id);
      const Vec2 np(p.x, p.y);
      d.flown += (np - d.view.position).norm();
      d.view.position = np;
      d.view.velocity = {v.x, v.y};
      if (v.x != 0 || v.y != 0) d.view.heading_deg = planner::heading_deg({0, 0}, {v.x, v.y});
      d.view.vertical_speed = 0;
      if (d.view.phase == Phase::cruise && !d.waypoint_z.empty() && d.next_index < d.waypoints.size()) {
        // On a plane leg the altitude follows the leg: z along the segment flown.
        const Vec2 a = d.waypoints[d.next_index - 1], b = d.waypoints[d.next_index];
        const double len2 = (b - a).squaredNorm(), t = len2 > 0 ? std::clamp((np - a).dot(b - a) / len2, 0.0, 1.0) : 1.0;
        const double z = d.waypoint_z[d.next_index - 1] + t * (d.waypoint_z[d.next_index] - d.waypoint_z[d.next_index - 1]);
        d.view.vertical_speed = (z - d.view.altitude) / st.dt;
        d.view.altitude = z;
      }
    } else {
      d.view.velocity = {0, 0};
    }
    d.view.next_waypoint = d.view.phase == Phase::cruise ? d.waypoints[d.next_index] : d.view.position;
    d.view.returning = d.order >= 0 && !d.outbound;
    drain(sc, st, d);
  }
}

}  // namespace

struct World::Impl {
  explicit Impl(const ScenarioDef& s) : sc(s), st(sc) {}
  const ScenarioDef sc;  // the model: never changes
  State st;

  void step() {
    st.events.clear();
    // Events of changes made between steps (change_area) open this step's list.
    st.events.swap(st.between_steps);
    apply_timed_events(sc, st);
    apply_deferred_additions(sc, st);
    index_airborne(sc, st);
    release_orders(sc, st);
    recheck_held_orders(sc, st);
    update_pads(sc, st);
    // The dispatcher runs once a simulated second: an order waits at most 1 s.
    if (st.step_count % static_cast<std::uint64_t>(std::max(1.0, std::round(sc.step_hz))) == 0) dispatch(sc, st);
    move_obstacles(st);
    const auto check_every = static_cast<std::uint64_t>(std::max(1.0, std::round(0.1 * sc.step_hz)));
    const bool anything_moves = !st.moving.empty() || st.drones.size() > 1;
    for (Drone& d : st.drones)
      step_drone(sc, st, d, anything_moves && (st.step_count + static_cast<std::uint64_t>(d.view.id)) % check_every == 0);
    st.physics.step(st.dt);
    st.now = static_cast<double>(++st.step_count) * st.dt;
    count_collisions(st, st.physics.take_contacts());
    read_back(sc, st);
    assign_chargers(sc, st);
    index_airborne(sc, st);
    check_conflicts(sc, st);
    for (std::size_t i = 0; i < st.drones.size(); ++i) st.views[i] = st.drones[i].view;
  }

  bool finished() const {
    if (st.now >= sc.end_time) return true;
    for (const Order& o : st.orders)
      if (o.state == OrderState::waiting || o.state == OrderState::assigned) return false;
    if (st.next_timed < st.timed_order.size()) return false;
    for (const Drone& d : st.drones)
      if (active(d.view.phase)) return false;
    return true;
  }
};

World::World(const ScenarioDef& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step() { impl_->step(); }
std::span<const Event> World::step_events() const { return impl_->st.events; }
double World::time() const { return impl_->st.now; }
std::uint64_t World::steps() const { return impl_->st.step_count; }
bool World::finished() const { return impl_->finished(); }
std::span<const DroneView> World::drones() const { return impl_->st.views; }
std::vector<ObstacleView> World::obstacles() const {
  std::vector<ObstacleView> out;
  out.reserve(impl_->st.moving.size());
  int id = 0;
  for (const Moving& m : impl_->st.moving) out.push_back({id++, m.def.name, m.pos, m.vel, m.def.width, m.def.depth, m.def.height});
  return out;
}
const planner::Grid& World::map() const { return impl_->st.truth; }
std::span<const planner::Polygon> World::static_obstacles() const { return impl_->st.static_rects; }
std::uint64_t World::map_version() const { return impl_->st.map_version; }
const ScenarioDef& World::scenario() const { return impl_->sc; }
Counters World::counters() const { return current_counters(impl_->st); }
Metrics World::metrics() const { return full_metrics(impl_->st); }

SubmitResult World::change_area(const planner::Polygon& area, bool add, const std::string& by) {
  State& st = impl_->st;
  if (auto why = check_area(st, area, add)) return {false, *why};
  planner::Polygon applied = area;
  if (!add) applied.height_m = 1;  // freeing cells: the height is not used
  // The change's event belongs to the next step's list (callers read events after a step).
  std::vector<Event> step_list;
  step_list.swap(st.events);
  sim::change_area(impl_->sc, st, applied, add, by);
  st.between_steps.insert(st.between_steps.end(), st.events.begin(), st.events.end());
  st.events.swap(step_list);
  return {true, ""};
}

DronePlan World::plan(int drone) const {
  const Drone& d = impl_->st.drones.at(static_cast<std::size_t>(drone));
  DronePlan p;
  p.planner_us = d.plan_us;
  p.version = d.plan_version;
  if (d.view.phase == Phase::cruise || d.view.phase == Phase::change_layer) p.leg.assign(d.waypoints.begin(), d.waypoints.end());
  p.altitude = d.waypoint_z.empty() ? impl_->sc.layers[static_cast<std::size_t>(d.layer)] : d.view.altitude;
  if (!p.leg.empty()) p.leg_z = d.waypoint_z;
  p.stops = d.stops;
  p.goal = d.goal;
  p.to_goal = d.final_leg;
  return p;
}

SubmitResult World::submit(const OrderDef& order) {
  State& st = impl_->st;
  for (const Order& o : st.orders)
    if (o.def.id == order.id) return {false, "duplicate order id '" + order.id + "'"};
  bool unreachable = false;
  const std::optional<std::string> why = check_order(impl_->sc, st, order, &unreachable);
  // Cut off only until a scheduled removal: accepted, and held at its release.
  if (why && !(unreachable && removal_scheduled(impl_->sc, st))) return {false, *why};
  Order o(order);
  o.def.release = std::max(order.release, st.now);
  if (!why) o.checked_map = st.map_version;
  st.orders.push_back(o);
  queue_order(st, st.orders.size() - 1);
  return {true, ""};
}

std::uint64_t World::state_hash() const {
  // FNV-1a over the bytes of what defines the state.
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (const Drone& d : impl_->st.drones) {
    const double v[5] = {d.view.position.x(), d.view.position.y(), d.view.altitude, d.view.battery_wh, d.view.payload};
    mix(v, sizeof v);
    const int ph = static_cast<int>(d.view.phase);
    mix(&ph, sizeof ph);
  }
  for (const Moving& m : impl_->st.moving) mix(m.pos.data(), 2 * sizeof(double));
  return h;
}

}  // namespace autodrone::sim
