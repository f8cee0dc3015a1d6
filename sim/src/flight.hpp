#pragma once
// Room: flight. The flight phases and their timing, flying a leg (the flight
// controller), arriving at a stop or the goal, and failing.

#include "state.hpp"

namespace autodrone::sim {

inline constexpr double kDeliverSeconds = 2.0;     // s at the destination, on the ground
inline constexpr double kColumnLookahead = 600.0;  // s: how far ahead a drone looks for a gap over its destination
inline constexpr double kMaxHoldSeconds = 3.0;     // s stopped giving way: then it steps aside

/// Enters phase p for `duration` s (0: until something else ends it). Only
/// cruise and perceive are flown in the physics world; entering another phase
/// takes the body out of it and stops it.
void start_phase(State& st, Drone& d, Phase p, double duration);

/// Puts the drone on cruise layer `layer`: its altitude and collision filter.
void set_layer(const ScenarioDef& sc, State& st, Drone& d, int layer);

/// The drone fails (battery empty, no path, a scenario event): its order is
/// rejected with the reason and it leaves the physics world.
void fail(State& st, Drone& d, const std::string& why);

/// Flight controller, one step: toward the next waypoint at cruise speed,
/// slowing for the turn there (the sharper the deflection, the slower; the yaw
/// rate bounds it), never overshooting, under the speed cap of giving way. A
/// drone coming home takes the pad or hovers outside its surroundings.
void fly(const ScenarioDef& sc, State& st, Drone& d);

/// A timed phase ended (takeoff, perceive, descend, deliver, climb, land): the next one.
void timed_phase_done(const ScenarioDef& sc, State& st, Drone& d);

}  // namespace autodrone::sim
