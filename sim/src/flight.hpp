#pragma once
// Room: flight. The flight phases and their timing, flying a leg (the flight
// controller), arriving at a stop or the goal, and failing.

#include "state.hpp"

#include <cmath>

namespace autodrone::sim {

inline constexpr double kDeliverSeconds = 2.0;     // s at the destination, on the ground
inline constexpr double kColumnHoldSeconds = 5.0;  // s a change of layer holds for a drone in its column before it turns back
inline constexpr double kColumnLookahead = 600.0;  // s: how far ahead a drone looks for a gap over its destination
inline constexpr double kMaxHoldSeconds = 3.0;     // s stopped giving way: then it steps aside

/// Seconds to move `height` m vertically from a hover to a hover at `rate`
/// m/s with acceleration `a` m/s^2 (a trapezoidal profile; a triangle when short).
double vertical_seconds(double height, double rate, double a);

/// Seconds a change of altitude by dz m (up positive) takes at the drone's climb or descent rate.
inline double altitude_change_seconds(const ScenarioDef& sc, double dz) {
  return vertical_seconds(std::abs(dz), dz > 0 ? sc.drone.climb_rate : sc.drone.descent_rate, sc.drone.acceleration);
}

/// Enters phase p for `duration` s (0: until something else ends it). Only
/// cruise and perceive are flown in the physics world; entering another phase
/// takes the body out of it and stops it.
void start_phase(State& st, Drone& d, Phase p, double duration);

/// Enters vertical phase p (takeoff, descend, climb, land, change_layer),
/// flown to altitude `z` m at the climb or descent rate.
void start_vertical(State& st, Drone& d, Phase p, double z);

/// One step of vertical flight toward d.z_target: vz accelerates at most by
/// the drone's acceleration toward the climb or descent rate and slows in time
/// to stop there. True once there (z on the target, vz = 0).
bool climb_step(const ScenarioDef& sc, State& st, Drone& d);

/// Where the drone's way down ends, m: the order's drop point on the way out,
/// its base's pad on the way home (0 on the ground, a roof's pad above it).
double pad_altitude(const ScenarioDef& sc, const State& st, const Drone& d);

/// The lowest cruise layer above altitude `z` m (the first a drone on a pad
/// there climbs to; the highest if none is above it).
int layer_above(const ScenarioDef& sc, double z);

/// The layer nearest altitude `z` m (the memory a drone flying planes plans its stops through).
int nearest_layer(const ScenarioDef& sc, double z);

/// layer_choice planes: the altitude a drone hovers at over a pad at `z` m
/// (its own radius, the clearance and a metre above it, within the planes'
/// airspace): where a plane leg to it ends and the takeoff from it stops.
double approach_altitude(const ScenarioDef& sc, double z);

/// The altitude a takeoff or a delivery's climb from a pad at `z` m goes up
/// to: on layers, the layer given (or the lowest above the pad for -1); on planes, the approach altitude.
double cruise_altitude_over(const ScenarioDef& sc, double z, int layer = -1);

/// Puts the drone on cruise layer `layer`: its altitude and collision filter.
void set_layer(const ScenarioDef& sc, State& st, Drone& d, int layer);

/// The drone fails (battery empty, no path, a scenario event): its order is
/// rejected with the reason and it leaves the physics world.
void fail(State& st, Drone& d, const std::string& why);

/// Flight controller, one step: toward the next waypoint at cruise speed,
/// slowing for the turn there (the sharper the deflection, the slower; the yaw
/// rate bounds it), never overshooting, under the speed cap of giving way
/// (braking at most at brake_decel). A drone coming home takes the pad or
/// brakes to a hover outside its surroundings. An escape leg changes the
/// velocity vector by at most the acceleration a step.
void fly(const ScenarioDef& sc, State& st, Drone& d);

/// A timed phase ended (perceive, deliver) or a vertical one reached its
/// altitude (takeoff, descend, climb, land, change_layer): the next one.
void timed_phase_done(const ScenarioDef& sc, State& st, Drone& d);

}  // namespace autodrone::sim
