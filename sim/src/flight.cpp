// Room: flight (see flight.hpp).
#include "flight.hpp"

#include "events.hpp"
#include "fleet.hpp"
#include "metrics.hpp"
#include "pilot.hpp"
#include "traffic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace autodrone::sim {

void start_phase(State& st, Drone& d, Phase p, double duration) {
  if (d.view.phase != p)
    emit(st, EventType::phase_changed, d.view.id, d.view.order, std::string(to_string(d.view.phase)) + " -> " + to_string(p), d.view.position);
  d.view.phase = p;
  d.phase_until = st.now + duration;
  const bool flying = p == Phase::cruise || p == Phase::perceive;
  if (st.physics.drone_enabled(d.view.id) != flying) st.physics.set_drone_enabled(d.view.id, flying);
  if (!flying) st.physics.stop_drone(d.view.id);
}

void set_layer(const ScenarioDef& sc, State& st, Drone& d, int layer) {
  d.layer = layer;
  d.view.altitude = sc.layers[static_cast<std::size_t>(layer)];
  st.physics.set_drone_layer(d.view.id, layer);
}

void fail(State& st, Drone& d, const std::string& why) {
  emit(st, EventType::failure, d.view.id, d.view.order, why, d.view.position);
  ++st.counters.failures;
  reject_assigned(st, d, "drone failed: " + why);
  d.order = -1;
  start_phase(st, d, Phase::failed, 0);
  st.physics.set_drone_enabled(d.view.id, false);
}

namespace {

// The end of a leg: a stop (perceive there), or the goal (the way down).
void arrive(const ScenarioDef& sc, State& st, Drone& d) {
  st.physics.stop_drone(d.view.id);
  d.evading = false;
  if (!d.final_leg) {
    d.stops.push_back(d.waypoints.back());
    emit(st, EventType::stop_reached, d.view.id, d.view.order, "", d.waypoints.back());
    start_phase(st, d, Phase::perceive, sc.perception_time);
    return;
  }
  // Going down (and, to deliver, up again) the drone passes every altitude
  // under its layer and cannot step aside: it waits, hovering, until no
  // moving obstacle will come to its column in that time.
  const double down = d.view.altitude / sc.drone.descent_rate;
  const double vertical = d.outbound ? down + kDeliverSeconds + d.view.altitude / sc.drone.climb_rate : down;
  if (!column_clear(sc, st, d, vertical)) {
    // The routes are published, so the wait is known: hover until the
    // column will be clear for the whole way down (and up). A destination
    // no gap in the traffic ever opens over is given up at once, rather
    // than after hovering the battery down.
    const std::optional<double> from = column_clear_from(sc, st, d.view.position, vertical, kColumnLookahead);
    if (!from && d.outbound) {
      turn_back(sc, st, d, "the way down to the destination is never clear of moving obstacles");
      start_phase(st, d, Phase::perceive, sc.perception_time);
      return;
    }
    emit(st, EventType::replanned, d.view.id, d.view.order, "waiting for a moving obstacle to clear the way down", d.view.position);
    start_phase(st, d, Phase::perceive, from ? *from : sc.perception_time);
    return;
  }
  if (d.outbound) start_phase(st, d, Phase::descend, down);
  else start_phase(st, d, Phase::land, down);
}

}  // namespace

void fly(const ScenarioDef& sc, State& st, Drone& d) {
  const Vec2f bp = st.physics.drone_position(d.view.id);
  const Vec2 pos(bp.x, bp.y);
  if (!d.outbound && !d.evading) {
    // Coming home (a stop near the base included): take the pad, or hover
    // outside its surroundings until it is free. (An escape from a mover
    // is flown first.)
    const auto b = static_cast<std::size_t>(d.view.base);
    if ((pos - sc.bases[b].position).norm() < pad_hold_radius(sc)) {
      if (st.pad_owner[b] < 0) st.pad_owner[b] = d.view.id;
      if (st.pad_owner[b] != d.view.id) {
        st.physics.stop_drone(d.view.id);
        d.holding_for_pad = true;
        return;
      }
    }
  }
  d.holding_for_pad = false;
  const Vec2 wp = d.waypoints[d.next_index];
  const Vec2 to = wp - pos;
  const double dist = to.norm();
  const Vec2f bv = st.physics.drone_velocity(d.view.id);
  const double speed = std::hypot(bv.x, bv.y);
  if (dist < 1e-3 || dist <= speed * st.dt * 0.5) {
    st.physics.place_drone(d.view.id, wp);
    if (d.next_index + 1 < d.waypoints.size()) { ++d.next_index; return; }
    arrive(sc, st, d);
    return;
  }
  double v_turn = 0;  // speed allowed at the waypoint
  if (d.next_index + 1 < d.waypoints.size()) {
    const Vec2 next = d.waypoints[d.next_index + 1] - wp;
    const double cosang = to.dot(next) / (dist * std::max(1e-9, next.norm()));
    v_turn = sc.drone.cruise_speed * std::max(0.15, 0.5 * (1 + cosang));
    // The yaw rate bounds how fast it can turn: the turn takes angle / yaw_rate
    // seconds, during which it should drift at most a metre off the corner.
    const double turn_s = std::acos(std::clamp(cosang, -1.0, 1.0)) * 180 / std::numbers::pi / sc.drone.yaw_rate;
    if (turn_s > 0) v_turn = std::min(v_turn, 1.0 / turn_s);
  }
  const double a = sc.drone.acceleration;
  double v = std::min({sc.drone.cruise_speed, std::sqrt(v_turn * v_turn + 2 * a * dist), speed + a * st.dt, dist / st.dt});
  // Giving way to traffic: down to the cap, braking no harder than it can.
  if (v > d.speed_cap) v = std::max(d.speed_cap, std::min(v, speed - brake_decel(sc) * st.dt));
  st.physics.set_drone_velocity(d.view.id, to / dist * v);
}

void timed_phase_done(const ScenarioDef& sc, State& st, Drone& d) {
  switch (d.view.phase) {
    case Phase::takeoff:
      // Coming up into a layer beside a drone that is there: climb on slowly.
      if (layer_taken_here(sc, st, d, 0)) { d.phase_until = st.now + 1.0; break; }
      d.view.altitude = sc.layers[0];
      set_layer(sc, st, d, 0);
      start_phase(st, d, Phase::perceive, sc.perception_time);
      break;
    case Phase::perceive: perceive_and_plan(sc, st, d); break;
    case Phase::descend: start_phase(st, d, Phase::deliver, kDeliverSeconds); break;
    case Phase::deliver:
      record_delivery(sc, st, d);
      d.view.payload = 0;
      st.physics.set_drone_mass(d.view.id, mass(sc, d));
      start_phase(st, d, Phase::climb, d.view.altitude / sc.drone.climb_rate);
      break;
    case Phase::climb:
      if (layer_taken_here(sc, st, d, static_cast<std::size_t>(d.layer))) { d.phase_until = st.now + 1.0; break; }
      head_home(sc, d);
      start_phase(st, d, Phase::perceive, sc.perception_time);
      break;
    case Phase::land: {
      emit(st, EventType::returned, d.view.id, d.view.order, "", d.view.position);
      record_journey(sc, st, d, d.return_from, d.view.position);
      if (d.order >= 0) st.orders[static_cast<std::size_t>(d.order)].m.energy_wh = d.energy_at_takeoff - d.view.battery_wh;
      d.order = -1;
      d.view.order.clear();
      d.view.altitude = 0;
      start_phase(st, d, Phase::charging, 0);
      break;
    }
    default: break;
  }
}

}  // namespace autodrone::sim
