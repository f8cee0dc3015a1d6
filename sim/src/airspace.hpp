#pragma once
// Room: airspace. The static world as it is now (the truth): its obstacles as
// merged boxes for physics, which points are free or clear, the full-knowledge
// planners per layer, and changes to it (timed events, clients' areas).

#include "state.hpp"

#include <optional>

namespace autodrone::sim {

/// Rebuilds the static obstacles as few rectangles (runs of equal-layer cells
/// in a row, merged with identical runs in the rows above) and hands them to physics.
void build_statics(const ScenarioDef& sc, State& st);

/// Free at ground level: the cell under p (m) is not blocked.
bool ground_free(const State& st, const Vec2& p);

/// Height of the obstacle under p (m): 0 on the ground, a roof's altitude on a building.
double roof_at(const State& st, const Vec2& p);

/// p is at least r m from every blocked cell and from the map's edge.
bool clear_of_obstacles(const State& st, const Vec2& p, double r);

/// The drone's position keeps its radius plus clearance from the static
/// obstacles taller than `altitude` m: a plan can start there.
bool can_start(const ScenarioDef& sc, const State& st, const Drone& d, double altitude);

/// The full-knowledge planner of layer `layer` (built on first use, dropped when the map changes).
planner::Planner& global_planner(const ScenarioDef& sc, State& st, int layer);

/// pl.plan(from, to) (metres), with a query that ran out of memory thrown as
/// std::bad_alloc: the world must not go on as if that leg, order or optimum
/// had no path (a drone failed, an order refused for want of memory).
planner::PlanResult plan_or_throw(planner::Planner& pl, const Vec2& from, const Vec2& to);

/// The one check of an area a client adds or removes: nothing if it can be
/// applied, else the reason (too few points, a point not finite, a bad
/// height when adding, no cell covered).
std::optional<std::string> check_area(const State& st, const planner::Polygon& area, bool add);

/// Blocks (add) or frees the cells under the polygon's hull in the true world.
/// An obstacle never appears on top of a flying drone, nor in front of one
/// too close to stop: an addition that would cover one (with its clearance,
/// below the obstacle's height), or that a cruising drone's leg runs into
/// within its stopping distance and a second of flight, waits until the
/// drones have moved on (apply_deferred_additions). Once it is there, every
/// drone whose leg runs into it brakes and plans again.
void change_area(const ScenarioDef& sc, State& st, const planner::Polygon& area, bool add, const std::string& by);

/// Applies the deferred additions no drone is under any more.
void apply_deferred_additions(const ScenarioDef& sc, State& st);

}  // namespace autodrone::sim
