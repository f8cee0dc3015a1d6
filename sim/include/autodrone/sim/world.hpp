#pragma once
// The simulated world: drones flying delivery missions through a Box2D world of
// static and slowly moving obstacles. Fixed time step, fully deterministic:
// the same scenario gives the same event log, byte for byte. Callers step the
// world and read the step's events afterwards (Box2D v3 style); orders may be
// submitted between steps. No Box2D type appears here.

#include "autodrone/sim/phase.hpp"
#include "autodrone/sim/scenario.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace autodrone::sim {

// X(name): every kind of event, the one list of their names.
#define AUTODRONE_SIM_EVENT_TYPES(X)                                                                                        \
  X(order_released) X(order_assigned) X(order_rejected) X(takeoff) X(stop_reached) X(replanned) X(altitude_changed) X(delivered) \
  X(returned) X(charged) X(separation_lost) X(collision) X(failure) X(obstacle_added) X(obstacle_removed) X(phase_changed)   \
  X(base_closed) X(base_opened) X(order_held) X(order_resumed)

enum class EventType {
#define AUTODRONE_SIM_EVENT_ENUM(name) name,
  AUTODRONE_SIM_EVENT_TYPES(AUTODRONE_SIM_EVENT_ENUM)
#undef AUTODRONE_SIM_EVENT_ENUM
};
/// The event type's name as the event log spells it ("delivered", ...); "?" outside the list.
const char* to_string(EventType t);

/// One simulation event. Times in seconds of simulated time.
struct Event {
  double time = 0;
  EventType type = EventType::order_released;
  int drone = -1;          ///< -1 if none
  std::string order;       ///< empty if none
  std::string detail;      ///< reason or description
  Vec2 where{0, 0};        ///< position in metres, where it applies
  double altitude = 0;     ///< the drone's z then, m (0 for events of no drone)
};

/// The event as one JSON line, written by nlohmann/json: keys in a fixed order,
/// time rounded to the millisecond and positions to the millimetre, so that
/// logs compare byte for byte.
std::string to_json_line(const Event& e);

/// What a client sees of a drone.
struct DroneView {
  int id = 0;
  int base = 0;
  Phase phase = Phase::idle;
  Vec2 position{0, 0};     ///< m
  double altitude = 0;     ///< z, m above the ground
  double vertical_speed = 0;  ///< vz, m/s, up positive
  Vec2 velocity{0, 0};     ///< m/s
  double heading_deg = 0;  ///< counter-clockwise from +x
  double battery_wh = 0;
  double payload = 0;      ///< kg
  std::string order;       ///< order being served, or empty
  bool returning = false;  ///< on the way back to its base
  Vec2 next_waypoint{0, 0};
};

/// A drone's current journey: the leg it flies, the stops so far, the goal.
struct DronePlan {
  std::vector<Vec2> leg;    ///< waypoints of the current leg (empty unless cruising, or changing layer for it)
  double altitude = 0;      ///< the leg's cruise altitude, m (on a plane leg, the drone's altitude now)
  std::vector<double> leg_z;  ///< on a plane leg (layer_choice planes), each waypoint's altitude, m; empty for a level leg
  std::vector<Vec2> stops;  ///< intermediate stops reached on this journey
  Vec2 goal{0, 0};          ///< destination, or home on the way back
  bool to_goal = false;     ///< the leg ends at the goal
  double planner_us = 0;    ///< planner wall time spent making the leg (not part of the event log)
  std::uint64_t version = 0;  ///< increments whenever the leg changes
};

/// What a client sees of a slowly moving obstacle: an axis-aligned box.
struct ObstacleView {
  int id = 0;
  std::string name;
  Vec2 position{0, 0};  ///< centre, m
  Vec2 velocity{0, 0};  ///< m/s
  double width = 0, depth = 0, height = 0;  ///< m
};

struct OrderMetrics {
  std::string id;
  bool delivered = false;
  bool rejected = false;
  std::string reason;        ///< rejection reason
  double wait_s = 0;         ///< release to takeoff
  double flight_s = 0;       ///< takeoff to delivery
  double distance_m = 0;     ///< flown on the way out
  double energy_wh = 0;      ///< whole round trip
  int stops = 0;             ///< intermediate stops on the way out
  int replans = 0;
  double greedy_ratio = 0;   ///< flown distance / optimum with full knowledge of the static world
  bool on_time = true;
};

/// One journey: base to destination (outbound) or back.
struct JourneyMetrics {
  int drone = 0;
  std::string order;
  bool outbound = true;
  int stops = 0;
  int replans = 0;
  double flown_m = 0;
  double optimum_m = 0;     ///< shortest path with full knowledge of the static world, best layer
  double greedy_ratio = 0;  ///< flown / optimum
};

struct Metrics {
  double sim_time = 0;
  std::uint64_t steps = 0;
  int orders = 0, delivered = 0, rejected = 0, pending = 0;
  int collisions = 0, separation_losses = 0, failures = 0;
  int injected_failures = 0;   ///< of the failures, those a timed `fail_drone` event caused
  double deliveries_per_hour = 0;
  double energy_wh = 0;        ///< drawn from the batteries by the whole fleet, every phase and journey (failed ones too), Wh
  double utilisation = 0;      ///< fraction of drone time spent away from idle and charging
  double on_time_rate = 1;
  double greedy_ratio_mean = 0, greedy_ratio_max = 0;
  double greedy_ratio_p50 = 0, greedy_ratio_p95 = 0;  ///< over the delivered orders
  std::map<std::string, int> replans_by_reason;  ///< "to stop", "to goal", "moving obstacle ahead", ...
  std::vector<int> layer_choices;  ///< legs planned on each layer (scenario order), as chosen at the stops
  std::uint64_t planner_calls = 0;
  double planner_us_p50 = 0, planner_us_p99 = 0;  ///< wall-clock; not part of the event log
  std::vector<OrderMetrics> per_order;
  std::vector<JourneyMetrics> journeys;  ///< every completed journey, in completion order
};

/// The run's counters, kept as it goes: reading them costs O(1), whatever the
/// fleet or the order book (the status topic and the progress line read
/// these; Metrics is the final report's full copy).
struct Counters {
  double sim_time = 0;        ///< s
  std::uint64_t steps = 0;
  int orders = 0;             ///< released so far
  int delivered = 0, rejected = 0, pending = 0;
  int delivered_on_time = 0;
  int collisions = 0, separation_losses = 0, failures = 0, injected_failures = 0;
  double on_time_rate = 1;    ///< of the delivered orders
  double deliveries_per_hour = 0;
  double energy_wh = 0;       ///< drawn from the batteries by the whole fleet so far (charging not subtracted), Wh
  std::uint64_t planner_calls = 0;
  double planner_us_p99 = 0;  ///< from a log-spaced histogram: within 2 % of the exact figure; wall-clock
};

/// Outcome of submitting an order.
struct SubmitResult {
  bool accepted = false;
  std::string reason;  ///< why it was rejected
};

class World {
 public:
  /// Builds the world for a scenario. Throws ScenarioError, naming the file and
  /// field, on input the loader cannot judge alone: an order stream on a map
  /// that leaves no room for its destinations.
  explicit World(const ScenarioDef& scenario);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Advances one fixed step of 1/step_hz seconds.
  void step();
  /// Events of the last step, in a stable order.
  std::span<const Event> step_events() const;
  /// Submits an order between steps. Every check of an order lives here (the
  /// dispatcher trusts what was accepted): a finite destination on the map,
  /// clear of obstacles and reachable from a base in range; a finite payload in
  /// [0, max_payload] kg; a finite deadline if any; an id not used before.
  SubmitResult submit(const OrderDef& order);

  double time() const;          ///< simulated seconds
  std::uint64_t steps() const;
  /// True when every order is settled and every drone is home, or the end time passed.
  bool finished() const;
  std::span<const DroneView> drones() const;
  /// The slowly moving obstacles now, in scenario order (id = index).
  std::vector<ObstacleView> obstacles() const;
  /// The static obstacles now (timed events and change_area alter it).
  const planner::Grid& map() const;
  /// The static obstacles as merged rectangles (counter-clockwise, metres) with their tallest height.
  std::span<const planner::Polygon> static_obstacles() const;
  /// Increments whenever the static map changes.
  std::uint64_t map_version() const;
  /// Between steps: blocks (add) or frees every cell under the polygon's convex
  /// hull, with height area.height_m (m, finite and > 0 when adding; ignored when
  /// freeing); `by` names who asked (it appears in the event's detail).
  /// Rejected with the reason if the polygon has fewer than 3 points, a point
  /// is not finite, or it covers no cell. The one check of an area.
  SubmitResult change_area(const planner::Polygon& area, bool add, const std::string& by);
  /// The current plan of drone `drone` (0 <= drone < drones().size()).
  DronePlan plan(int drone) const;
  /// The run's counters so far, in O(1).
  Counters counters() const;
  /// The full metrics: per order, per journey, exact planner percentiles. Costs
  /// O(orders + journeys + planner calls log planner calls): for reports, not per step.
  Metrics metrics() const;
  const ScenarioDef& scenario() const;
  /// A hash of the world state (positions, phases, batteries), for determinism checks.
  std::uint64_t state_hash() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What a runner measured of a whole run (wall-clock figures, not part of the simulation).
struct RunFigures {
  double real_time_factor = 0;  ///< sim time / wall time
  double peak_memory_mb = 0;    ///< peak resident memory
};

/// Checks the scenario's expect: block; returns the failed conditions (empty =
/// all hold). Conditions on the run's figures are checked only if `run` is given.
std::vector<std::string> check_expectations(const ExpectDef& expect, const Metrics& m, const RunFigures* run = nullptr);

}  // namespace autodrone::sim
