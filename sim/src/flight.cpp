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

double vertical_seconds(double height, double rate, double a) {
  if (height <= 0) return 0;
  return height >= rate * rate / a ? height / rate + rate / a : 2 * std::sqrt(height / a);
}

void start_phase(State& st, Drone& d, Phase p, double duration) {
  if (d.view.phase != p)
    emit(st, EventType::phase_changed, d.view.id, d.view.order, std::string(to_string(d.view.phase)) + " -> " + to_string(p), d.view.position);
  d.view.phase = p;
  d.phase_until = st.now + duration;
  const bool flying = p == Phase::cruise || p == Phase::perceive;
  if (st.physics.drone_enabled(d.view.id) != flying) st.physics.set_drone_enabled(d.view.id, flying);
  if (!flying) st.physics.stop_drone(d.view.id);
}

void start_vertical(State& st, Drone& d, Phase p, double z) {
  start_phase(st, d, p, 0);
  d.z_target = z;
}

bool climb_step(const ScenarioDef& sc, State& st, Drone& d) {
  double& z = d.view.altitude;
  double& vz = d.view.vertical_speed;
  const double dz = d.z_target - z, a = sc.drone.acceleration, dt = st.dt;
  if (std::abs(dz) < 1e-9 && std::abs(vz) <= a * dt + 1e-12) {
    z = d.z_target;
    vz = 0;
    return true;
  }
  const double rate = dz > 0 ? sc.drone.climb_rate : sc.drone.descent_rate;
  // The fastest it may go and still stop on the target: sqrt(2 a |dz|).
  double room = std::abs(dz);
  if (sc.avoidance) {
    // A drone in the column ahead (within the separation across, between here
    // and the target) is not flown into: the climb or descent stops the
    // vertical separation short of it and holds there until it has moved on.
    const double across = 2 * sc.drone.radius + sc.clearance + 0.5;
    for_each_drone_near(st, d.view.position, across, [&](const Drone& o) {
      if (o.view.id == d.view.id || !active(o.view.phase) || (o.view.position - d.view.position).norm() >= across) return;
      // Two drones flying up and down one column: the lower id goes on, the other holds (no deadlock).
      if (vertical(o.view.phase) && o.view.id > d.view.id) return;
      const double ahead = (o.view.altitude - z) * (dz > 0 ? 1 : -1);
      if (ahead <= 0 || ahead > std::abs(dz) + sc.vertical_separation) return;
      room = std::min(room, std::max(0.0, ahead - sc.vertical_separation - 0.25));
    });
  }
  const double want = std::copysign(std::min(rate, std::sqrt(2 * a * room)), dz);
  vz += std::clamp(want - vz, -a * dt, a * dt);
  const double move = vz * dt;
  if (room < std::abs(dz) && std::abs(vz) < 1e-12) {
    // Holding short of a drone in the column. A change of layer held for
    // kColumnHoldSeconds turns back to the layer it left: the drone in the
    // way may be waiting for this column to clear, and the way back is free.
    if (d.column_held_since < 0) d.column_held_since = st.now;
    if (d.view.phase == Phase::change_layer && !d.change_reverted && d.layer_before >= 0 && st.now - d.column_held_since >= kColumnHoldSeconds) {
      d.change_reverted = true;
      d.layer = d.layer_before;
      d.z_target = sc.layers[static_cast<std::size_t>(d.layer_before)];
      d.column_held_since = -1;
    }
    return false;
  }
  d.column_held_since = -1;
  if ((dz > 0 && move >= dz) || (dz < 0 && move <= dz) || std::abs(vz) < 1e-12) {
    // Reaching it this step: at the profile's end the speed is within a step's acceleration of 0.
    z = d.z_target;
    vz = 0;
    return true;
  }
  z += move;
  return false;
}

double pad_altitude(const ScenarioDef& sc, const State& st, const Drone& d) {
  if (d.outbound && d.order >= 0) return st.orders[static_cast<std::size_t>(d.order)].def.altitude;
  return sc.bases[static_cast<std::size_t>(d.view.base)].altitude;
}

int layer_above(const ScenarioDef& sc, double z) {
  for (std::size_t k = 0; k < sc.layers.size(); ++k)
    if (sc.layers[k] > z) return static_cast<int>(k);
  return static_cast<int>(sc.layers.size()) - 1;
}

int nearest_layer(const ScenarioDef& sc, double z) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < sc.layers.size(); ++k)
    if (std::abs(sc.layers[k] - z) < std::abs(sc.layers[best] - z)) best = k;
  return static_cast<int>(best);
}

double approach_altitude(const ScenarioDef& sc, double z) {
  return std::clamp(z + sc.drone.radius + sc.clearance + 1.0, sc.planes.floor, sc.planes.ceiling);
}

double cruise_altitude_over(const ScenarioDef& sc, double z, int layer) {
  if (sc.layer_choice == LayerChoice::planes) return approach_altitude(sc, z);
  return sc.layers[static_cast<std::size_t>(layer < 0 ? layer_above(sc, z) : layer)];
}

void set_layer(const ScenarioDef& sc, State& st, Drone& d, int layer) {
  d.layer = layer;
  d.view.altitude = sc.layers[static_cast<std::size_t>(layer)];
  d.view.vertical_speed = 0;
  // On planes a drone flies at any altitude: Box2D's per-layer filtering
  // cannot see its contacts, the 3D accounting counts them all.
  st.physics.set_drone_layer(d.view.id, sc.layer_choice == LayerChoice::planes ? -1 : layer);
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
  const double a = sc.drone.acceleration;
  const double pad = pad_altitude(sc, st, d);
  if (sc.avoidance) {
    // Another drone on a layer it would pass, beside the column, or in it: hover until it has gone.
    for (std::size_t k = 0; k < sc.layers.size(); ++k)
      if (sc.layers[k] < d.view.altitude && sc.layers[k] > pad && layer_taken_here(sc, st, d, k)) {
        emit(st, EventType::replanned, d.view.id, d.view.order, "waiting for a drone to clear the way down", d.view.position);
        start_phase(st, d, Phase::perceive, sc.perception_time);
        return;
      }
  }
  const double drop = std::max(0.0, d.view.altitude - pad);
  const double down = vertical_seconds(drop, sc.drone.descent_rate, a);
  const double vertical = d.outbound ? down + kDeliverSeconds + vertical_seconds(drop, sc.drone.climb_rate, a) : down;
  if (sc.avoidance && !column_clear(sc, st, d, vertical)) {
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
  start_vertical(st, d, d.outbound ? Phase::descend : Phase::land, pad);
}

}  // namespace

void fly(const ScenarioDef& sc, State& st, Drone& d) {
  const Vec2f bp = st.physics.drone_position(d.view.id), bv = st.physics.drone_velocity(d.view.id);
  const Vec2 pos(bp.x, bp.y);
  const double speed = std::hypot(bv.x, bv.y);
  double cap = d.speed_cap;  // m/s: giving way to traffic, or holding for the pad
  d.holding_for_pad = false;
  if (!d.outbound && !d.evading) {
    // Coming home (a stop near the base included): take the pad, or brake
    // along the leg to a hover outside its surroundings until it is free. It
    // looks ahead by its stopping distance, so that it stops outside them.
    // (An escape from a mover is flown first.)
    const auto b = static_cast<std::size_t>(d.view.base);
    const double to_pad = (pos - sc.bases[b].position).norm(), stopping = speed * speed / (2 * brake_decel(sc));
    if (to_pad < pad_hold_radius(sc) && st.pad_owner[b] < 0) st.pad_owner[b] = d.view.id;
    if (to_pad < pad_hold_radius(sc) + stopping && st.pad_owner[b] >= 0 && st.pad_owner[b] != d.view.id) {
      d.holding_for_pad = true;
      cap = 0;
      if (speed == 0) return;  // hovering there
    }
  }
  const Vec2 wp = d.waypoints[d.next_index];
  const Vec2 to = wp - pos;
  const double dist = to.norm();
  if (dist < 1e-3 || dist <= speed * st.dt * 0.5) {
    st.physics.place_drone(d.view.id, wp);
    note_on_trail(d, wp);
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
  // Under a cap: down to it, braking no harder than it can.
  if (v > cap) v = std::max(cap, std::min(v, speed - brake_decel(sc) * st.dt));
  Vec2 vel = to / dist * v;
  if (d.evading) {
    // An escape starts from whatever the drone was doing: its velocity turns at most at the braking rate.
    const Vec2 now(bv.x, bv.y), change = vel - now;
    const double most = brake_decel(sc) * st.dt;
    if (change.norm() > most) vel = now + change * (most / change.norm());
  }
  st.physics.set_drone_velocity(d.view.id, vel);
}

void timed_phase_done(const ScenarioDef& sc, State& st, Drone& d) {
  switch (d.view.phase) {
    case Phase::takeoff:
      // Coming up into a layer beside a drone that is there: hover a second
      // more, unless a mover is coming (then it takes the layer, and gets out of the way there).
      if (sc.avoidance && layer_taken_here(sc, st, d, static_cast<std::size_t>(d.layer)) && !hover_threatened(sc, st, d)) { d.phase_until = st.now + 1.0; break; }
      set_layer(sc, st, d, d.layer);
      if (sc.layer_choice == LayerChoice::planes) d.view.altitude = d.z_target;  // the approach altitude over the pad, not a layer's
      start_phase(st, d, Phase::perceive, sc.perception_time);
      break;
    case Phase::perceive: perceive_and_plan(sc, st, d); break;
    case Phase::descend: start_phase(st, d, Phase::deliver, kDeliverSeconds); break;
    case Phase::deliver:
      record_delivery(sc, st, d);
      d.view.payload = 0;
      st.physics.set_drone_mass(d.view.id, mass(sc, d));
      start_vertical(st, d, Phase::climb, cruise_altitude_over(sc, d.view.altitude, d.layer));
      break;
    case Phase::climb:
      if (sc.avoidance && layer_taken_here(sc, st, d, static_cast<std::size_t>(d.layer)) && !hover_threatened(sc, st, d)) {
        d.phase_until = st.now + 1.0;
        break;
      }
      head_home(sc, d);
      start_phase(st, d, Phase::perceive, sc.perception_time);
      break;
    case Phase::change_layer:
      // At the new layer: fly the leg planned for it, unless the map changed
      // meanwhile or the change turned back (then it looks again).
      set_layer(sc, st, d, d.layer);
      if (d.plan_map != st.map_version || d.change_reverted) start_phase(st, d, Phase::perceive, 0);
      else start_phase(st, d, Phase::cruise, 0);
      break;
    case Phase::land: {
      emit(st, EventType::returned, d.view.id, d.view.order, "", d.view.position);
      record_journey(sc, st, d, d.return_from, d.view.position);
      if (d.order >= 0) st.orders[static_cast<std::size_t>(d.order)].m.energy_wh = d.energy_at_takeoff - d.view.battery_wh;
      d.order = -1;
      d.view.order.clear();
      start_phase(st, d, Phase::charging, 0);
      break;
    }
    default: break;
  }
}

}  // namespace autodrone::sim
