#pragma once
// Room: perception. What a drone sees at a stop (the window of the perception
// radius, at the planning precision), what it remembers of it (its memory, or
// the fleet's), and where the things that move will be: moving obstacles and
// other drones, predicted along what they publish.

#include "state.hpp"

namespace autodrone::sim {

/// Anything that moves and that a drone could meet: a moving obstacle or another drone.
struct Mover {
  Vec2 pos, vel;
  double hx, hy;                   // half extents, m
  double speed;                    // m/s, for the growing margin
  const Drone* drone = nullptr;    // the drone it is, if it is one
  const Moving* moving = nullptr;  // the moving obstacle it is, if it is one
};

/// Where drone o will be after t s if it flies its current leg as planned:
/// speeding up to cruise (or holding its speed while it gives way) and stopping
/// at the leg's end. Traffic is predicted by the legs drones fly, which the
/// fleet shares (as in UTM), not by straight lines.
Vec2 drone_position_after(const ScenarioDef& sc, const Drone& o, double t);

/// Where drone o means to be after t s: as drone_position_after, but at the
/// speed it would fly if nobody were in its way (its speed cap ignored).
Vec2 drone_intent_after(const ScenarioDef& sc, const Drone& o, double t);

/// Who goes first when drones wait for each other in a world of one layer
/// (a jam where each hovers in the others' way, and no other layer to take):
/// a drone planning after a wait goes before a drone that hovers waiting too
/// and has more charge left (ties: the higher id). The order is strict, so of
/// two waiting drones exactly one plans through the other, and the other steps
/// out of its way (yields_to). Charge only falls while a drone waits, so one
/// that yields long enough comes first in its turn. Drones over a base (which
/// may hold the pad's column) are planned round as before. With several
/// layers a jam is left by changing layer, and nobody goes before anyone.
bool goes_before(const ScenarioDef& sc, const Drone& a, const Drone& b);

/// Hovering drone h is to step out of cruising drone c's way: c flies a leg
/// planned through h by goes_before, and still comes before it.
bool yields_to(const ScenarioDef& sc, const Drone& h, const Drone& c);

/// Where a mover will be after t s: a drone along its shared leg, a moving
/// obstacle along its published route.
Vec2 mover_position_after(const ScenarioDef& sc, const Mover& m, double t);

/// The movers a drone at `altitude` m could meet within `range` m: moving
/// obstacles taller than it, airborne drones on its layer, and drones that
/// hold a column (climbing, descending, or over a base holding its pad).
/// include_close: also the drones already closer than twice the clearance
/// radius (left out for planning, which could not start otherwise). The result
/// is a buffer reused by the next call: copy it to keep it across one.
const std::vector<Mover>& movers_for(const ScenarioDef& sc, const State& st, const Drone& self, double altitude, double range, bool include_close = false);

/// The window a drone perceives, as a grid in its own frame: cells farther than
/// the perception radius are unknown and so treated as blocked; static
/// obstacles taller than the altitude and (with_moving) movers where they will
/// be during the next leg are blocked.
struct Window {
  planner::Grid grid;
  Vec2 origin{0, 0};  // world position of the window grid's (0, 0)
  int blocked = 0;    // perceived static obstacle cells
};
Window perceive(const ScenarioDef& sc, const State& st, const Drone& d, double altitude, bool with_moving = true);

/// What the drone has perceived of `layer` (its own memory, or the fleet's).
PerceivedLayer& perceived(const ScenarioDef& sc, State& st, Drone& d, std::size_t layer);

/// The planner through what the drone has perceived on `layer`, over the
/// whole map: cells it has not seen are free (the free-space assumption),
/// cells it has seen hold what it saw; blockages last seen before
/// `forget_before` s are left out (tried again). Valid until the next call.
planner::Planner& memory(const ScenarioDef& sc, State& st, Drone& d, std::size_t layer,
                         double forget_before = -std::numeric_limits<double>::infinity());

/// Updates the drone's memory from its window; returns the number of static
/// obstacle cells it sees on each layer (for the paper's layer heuristic).
std::vector<int> remember(const ScenarioDef& sc, State& st, Drone& d);

}  // namespace autodrone::sim
