#pragma once
// Room: traffic. Beyond the paper, in flight: threats ahead and around a
// hovering drone, escapes, giving way to other drones, who holds a layer or a
// column, and when the way down over a point is clear of moving obstacles.

#include "state.hpp"

#include <optional>

namespace autodrone::sim {

/// Hardest braking a drone does to give way, m/s^2.
inline double brake_decel(const ScenarioDef& sc) { return 2 * sc.drone.acceleration; }

/// Distance two drones keep when they can, m: their separation plus a margin.
double separation_guard(const ScenarioDef& sc);

/// Marks the airborne drones over a base (they hold the column there); after the spatial index is rebuilt.
void mark_over_base(const ScenarioDef& sc, State& st);

/// A mover's footprint, grown by the clearance and by how far it strays from
/// its predicted track, meets the next 3 s of the cruising drone's path.
bool threatened(const ScenarioDef& sc, const State& st, const Drone& d);

/// Braking along its leg now (at brake_decel, then hovering 3 s where it
/// stops), the cruising drone would meet a mover's predicted position: it
/// would stop in the mover's way.
bool braking_meets_mover(const ScenarioDef& sc, const State& st, const Drone& d);

/// A mover will reach the hovering drone (perceiving, or waiting) within 3 s.
bool hover_threatened(const ScenarioDef& sc, const State& st, const Drone& d);

/// A short escape leg, free of static obstacles, in the direction that keeps
/// farthest from the movers' predicted positions over the next 8 s (keeping
/// the separation from drones first). The manoeuvre is modelled as it is
/// flown: from the drone's current velocity, turning at most at brake_decel,
/// and every point of it in free space. False if there is none (not searched
/// again for 1 s).
bool evade(const ScenarioDef& sc, State& st, Drone& d, const char* why = "evading a moving obstacle");

/// Tactical separation: sets d.speed_cap (m/s; infinite: nobody to give way
/// to) so that the cruising drone gives way to the drones it would otherwise
/// come too close to within its stopping time plus 2 s: to a drone that hovers
/// or gives way itself, and to a cruising drone with a lower id (a fixed right
/// of way, so two drones never both wait for the other).
void give_way(const ScenarioDef& sc, State& st, Drone& d);

/// Another airborne drone is on `layer` next to d, or will pass it within the
/// next 4 s (or the time the change of altitude there takes, if longer), or a
/// moving obstacle that reaches that high can get there: a drone changing to
/// that layer at a stop would appear beside it.
bool layer_taken_here(const ScenarioDef& sc, const State& st, const Drone& d, std::size_t layer);

/// No moving obstacle taller than `above` m comes within the clearance (plus a
/// metre) of the drone's column over the next `seconds`, following the published routes.
bool column_clear(const ScenarioDef& sc, const State& st, const Drone& d, double seconds, double above = 0);

/// The earliest time (s from now, at most `lookahead`) from which no moving
/// obstacle comes to the column over c for `seconds`, as column_clear checks
/// it; nothing if there is none.
std::optional<double> column_clear_from(const ScenarioDef& sc, const State& st, const Vec2& c, double seconds, double lookahead);

}  // namespace autodrone::sim
