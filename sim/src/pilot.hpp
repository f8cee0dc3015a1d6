#pragma once
// Room: pilot. The paper's loop at every stop: perceive, remember, choose the
// layer, plan the next leg (toward the goal through the memory, or to the
// greedy stop on the window's edge), wait for movers, turn back when the
// battery or the way says so.

#include "state.hpp"

#include <cstdint>
#include <string>

namespace autodrone::sim {

/// What planning a leg found, as Detour's dtStatus: a success or failure bit
/// and detail bits. Control flow reads the bits; the reason text for events
/// is made from them (reason()).
struct LegStatus {
  enum Bit : std::uint32_t {
    success = 1u << 0,
    failure = 1u << 1,
    to_goal = 1u << 2,            ///< success: the leg ends at the goal
    movers_only = 1u << 3,        ///< without the movers the leg would exist and not be far longer (route found)
    no_route = 1u << 4,           ///< failure: no path to the goal through what the drone has perceived
    invalid_start = 1u << 5,      ///< failure: a plan cannot start where the drone is (detail: planner_reason)
    movers_block = 1u << 6,       ///< failure: movers block the way out of the window
    no_window_exit = 1u << 7,     ///< failure: no path out of the perceived window
    invalid_endpoint = 1u << 8,   ///< failure: the planner refused an endpoint (detail: planner_reason)
  };
  std::uint32_t bits = 0;
  std::string planner_reason;  ///< the planner's words, for invalid_start and invalid_endpoint

  bool has(Bit b) const { return (bits & b) != 0; }
  bool succeeded() const { return has(success); }
  /// The reason text of a failure, for events and reports.
  std::string reason() const;
};

/// A planned leg: its waypoints (world m, from the drone's position) on success.
struct LegPlan {
  LegStatus status;
  std::vector<Vec2> waypoints;
  std::vector<double> z;  ///< on a plane leg, the altitude of each waypoint (m); empty: flown level
  double route_m = 0;  ///< the way round the static world on the layer, as perceived (infinite without one)
};

/// The next leg on `layer`: the path through what the drone has perceived (the
/// unseen taken as free) to the goal, flown as far as it stays in the window;
/// the leg itself is planned in the window, with movers where they will be.
LegPlan leg_toward_goal(const ScenarioDef& sc, State& st, Drone& d, std::size_t layer);

/// layer_choice planes, the paper's alternative: the shortest of the planes
/// through the drone (S) and the next stop, rotated about the line joining
/// them (planner/plane.hpp), cut through the window as perceived, with the
/// moving obstacles where they will be. The next stop is where the route
/// through the memory (of the layer nearest its altitude) leaves the window,
/// at the altitude that brings it to the goal's approach altitude in
/// proportion to the way covered (the goal itself when in the window). Fails
/// when no plane holds a feasible leg (too steep for the climb or descent
/// rate, or blocked); the caller then changes to a layer as fewest_cells does.
LegPlan plane_leg(const ScenarioDef& sc, State& st, Drone& d);

/// The next leg home by the way the drone came (its trail since it left the
/// base, known free): to the earliest point of the trail that the trail
/// reaches from here inside the window, planned in the window with movers.
LegPlan leg_back_along_trail(const ScenarioDef& sc, State& st, Drone& d);

/// A leg inside the perceived window: straight to the goal if it lies in the
/// window and can be reached there; otherwise to the greedy stop on the
/// window's edge minimising local path length plus the straight line on to
/// the goal (docs/simulation.md), a candidate near an earlier stop paying a penalty.
LegPlan greedy_leg(const ScenarioDef& sc, State& st, const Drone& d, double altitude);

/// Whether the battery no longer covers the rest of the mission: the routes to
/// the goal and from it home as far as perceived (unseen taken as free), with
/// their stops, the descent, drop and climb there, plus the reserve.
bool must_turn_back(const ScenarioDef& sc, State& st, Drone& d);

/// Gives up the order (rejected with the reason) and heads home from here.
void turn_back(const ScenarioDef& sc, State& st, Drone& d, const std::string& why);

/// A new journey home from where the drone is.
void head_home(const ScenarioDef& sc, Drone& d);

/// How long a waiting drone hovers before it looks again, s: the perception
/// time, growing to four times it over a long wait.
double wait_seconds(const ScenarioDef& sc, const Drone& d);

/// At a stop (or after takeoff): remember what it sees, choose the layer, plan
/// the next leg and start flying it, or wait, or fail.
void perceive_and_plan(const ScenarioDef& sc, State& st, Drone& d);

}  // namespace autodrone::sim
