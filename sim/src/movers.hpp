#pragma once
// Room: movers. The slowly moving obstacles along their published routes (a
// crane's operating area is published, as a NOTAM is): moving them each step,
// and where one will be after a given time.

#include "state.hpp"

namespace autodrone::sim {

/// The waypoint a mover heads for once it reaches waypoint `next`: round a
/// loop, or back and forth, turning round at either end.
void next_route_waypoint(const MovingObstacleDef& def, std::size_t& next, int& direction);

/// Moves a point `distance` m along the route from pos, heading for waypoint
/// `next` in `direction`, round the route's turns.
void advance_on_route(const MovingObstacleDef& def, double distance, Vec2& pos, std::size_t& next, int& direction);

/// Where mover m will be after t s on its route.
Vec2 route_position_after(const Moving& m, double t);

/// Moves every mover one step along its route (physics bodies included).
void move_obstacles(State& st);

}  // namespace autodrone::sim
