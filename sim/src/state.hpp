#pragma once
// The simulation's mutable state (MuJoCo's mjData to the scenario's mjModel):
// everything a step changes, and nothing else. The scenario (ScenarioDef) is the
// constant model beside it; the rooms are free functions over
// (const ScenarioDef&, State&).

#include "memory.hpp"
#include "physics.hpp"
#include "spatial_index.hpp"

#include "autodrone/planner/planner.hpp"
#include "autodrone/sim/world.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace autodrone::sim {

// Deterministic uniform doubles in [0, 1) from a 64-bit stream (the standard
// distributions are implementation-defined, the engine is not).
struct Random {
  std::mt19937_64 engine;
  explicit Random(std::uint64_t seed) : engine(seed) {}
  double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
};

enum class OrderState { waiting, assigned, delivered, rejected };

struct Order {
  explicit Order(OrderDef d) : def(std::move(d)) {}
  OrderDef def;
  OrderState state = OrderState::waiting;
  bool released = false;
  std::uint64_t checked_map = ~0ull;  // map version its feasibility was checked at (~0: never)
  bool held = false;                  // unreachable until a scheduled removal of an obstacle: not dispatched
  int given_up = 0;                   // times a drone gave it up as unreachable as perceived
  OrderMetrics m;
  double takeoff_time = 0;
};

struct Drone {
  DroneView view;
  int layer = 0;
  double phase_until = 0;          // s: end of a timed phase (perceive, deliver), or the earliest end of a vertical one
  double z_target = 0;             // m: where a vertical phase ends
  bool braking = false;            // braking along its leg for a threat ahead, then it looks again
  int order = -1;                  // index into State::orders
  bool outbound = false;           // flying to the destination (else home)
  Vec2 goal{0, 0};
  std::vector<Vec2> waypoints;     // the leg being flown, world metres
  std::vector<double> waypoint_z;  // altitudes of its waypoints on a plane leg (layer_choice planes), m; empty: flown level
  std::size_t next_index = 0;      // index into waypoints of the one it flies to
  bool final_leg = false;          // the leg ends at the goal
  std::vector<Vec2> stops;         // stops of this journey
  double flown = 0;                // metres flown on this journey
  int replans = 0;
  int waits = 0;                   // consecutive waits for a moving obstacle
  bool right_of_way = false;       // its leg was planned after a wait, through the waiting drones it goes before (goes_before)
  std::vector<PerceivedLayer> memory;  // what it has perceived, per layer (memory: drone)
  std::vector<Vec2> trail;         // where it has flown since it left its base: the way it knows is free
  int highest_layer = 0;           // the highest layer flown since it left its base
  bool retrace = false;            // homebound by the way it came (it gave its order up)
  int forgotten_tries = 0;         // plans of this journey through a memory with old blockages forgotten
  bool on_charger = false;
  bool evading = false;            // flying an escape leg: not braked by the in-flight check
  bool over_base = false;          // airborne near a base this step (set with the spatial index)
  Vec2 return_from{0, 0};          // where the way home began
  Vec2 origin{0, 0};               // where the outbound journey began (its base)
  double speed_cap = std::numeric_limits<double>::infinity();  // m/s, set by traffic (see give_way)
  double held_since = -1;          // when giving way stopped it (-1: not stopped)
  double column_held_since = -1;   // when a drone in its column stopped its climb or descent (-1: not stopped)
  int layer_before = -1;           // the layer a change of layer left (-1: none)
  bool change_reverted = false;    // the change of layer turned back to layer_before
  double evade_retry_at = 0;       // a failed escape search is not repeated before this time
  double last_ahead = -1;          // when the in-flight check last stopped it
  bool holding_for_pad = false;    // hovering near its base until the pad is free
  int ahead_streak = 0;            // in-flight stops in quick succession
  // What remember() last saw, to skip looking again from the same place.
  bool remembered = false;
  Vec2 remembered_at{0, 0};
  std::uint64_t remembered_version = 0;
  std::vector<int> remembered_counts;
  double energy_at_takeoff = 0;    // Wh
  double busy_time = 0;            // s away from idle and charging
  double plan_us = 0;              // planner wall time spent making the current leg
  std::uint64_t plan_map = 0;      // the static map's version the current leg was planned on
  std::uint64_t plan_version = 0;  // increments whenever the leg changes
};

struct Moving {
  explicit Moving(MovingObstacleDef d) : def(std::move(d)) {}
  MovingObstacleDef def;
  std::size_t next = 1;  // route waypoint it heads for
  int direction = 1;     // along the route (+1) or back (-1)
  Vec2 pos{0, 0};
  Vec2 vel{0, 0};        // current velocity, as a tracker would see it
};

/// Wall-clock planner times: every call (for the report's exact percentiles)
/// and a log-spaced histogram (for an O(1) p99 on the status topic).
struct PlannerClock {
  static constexpr int kBins = 1024;  // 2 % wide from 0.1 us: up to ~64 s
  std::vector<double> calls_us;
  std::array<std::uint32_t, kBins> histogram{};
  double leg_us = 0;  // all the time spent planning drones' legs (a leg's cost is the difference)
  /// Records one call of `us` microseconds.
  void add(double us);
  /// The q-quantile (0..1) from the histogram, within a bin's width (2 %).
  double quantile(double q) const;
};

struct State {
  /// Builds the world for `sc`: statics, movers, drones, the order book (the
  /// order stream drawn from sc.seed), timed events in time order.
  explicit State(const ScenarioDef& sc);

  planner::Grid truth;       // static obstacles now (timed events change it)
  double dt = 0.02;          // s
  double now = 0;            // s
  std::uint64_t step_count = 0;
  Random rng;
  int refine = 1;            // perception and planning at the map's precision / refine
  Physics physics;
  SpatialIndex index;        // airborne drones
  std::vector<Moving> moving;
  std::vector<Drone> drones;
  std::vector<DroneView> views;  // published copies, refreshed after each step
  std::vector<Order> orders;

  // Events.
  std::vector<Event> events;         // this step's
  std::vector<Event> between_steps;  // of calls made between steps (change_area), for the next step's list

  // The fleet's book.
  std::multimap<double, std::size_t> unreleased;  // (release time, order index)
  std::vector<std::size_t> timed_order;           // scenario events sorted by time
  std::size_t next_timed = 0;
  std::uint64_t held_checked_map = 0;             // map version the held orders were checked at
  // Each base's pad is held by one drone at a time: from takeoff until it has
  // left the pad's surroundings, and from its final approach until it lands.
  std::vector<int> pad_owner;
  std::vector<char> base_open;

  // The static world.
  std::vector<planner::Polygon> static_rects;  // merged rectangles of the static obstacles
  std::uint64_t map_version = 0;                // increments when the static map changes
  // An obstacle addition waiting for the drones under it to move on, with the
  // cells under it (found once: a step checks every waiting one).
  struct DeferredAddition {
    planner::Polygon area;
    std::string by;
    std::vector<planner::Cell> cells;
  };
  std::vector<DeferredAddition> deferred;
  std::map<int, std::unique_ptr<planner::Planner>> global;          // full-knowledge planner per layer
  std::vector<PerceivedLayer> fleet_memory;                         // memory: fleet, per layer
  std::vector<std::unique_ptr<MemoryPlanner>> memory_planners;      // per layer: plans through any memory

  // Accounting.
  Counters counters;
  // What the 3D accounting found last step, sorted (a conflict counts as it begins).
  std::vector<std::pair<int, int>> separated;      // drone pairs too close
  std::vector<std::pair<int, int>> touching;       // drone pairs colliding where Box2D cannot see them
  std::vector<std::pair<int, int>> near_obstacle;  // (drone, moving obstacle or -1 for a building) within the clearance
  std::vector<std::pair<int, int>> hitting;        // (drone, moving obstacle or -1) colliding where Box2D cannot see it
  std::vector<int> layer_choices;              // legs planned on each layer
  std::map<std::string, int> replans_by_reason;
  std::vector<JourneyMetrics> journeys;
  PlannerClock planner_clock;
};

/// Calls f(drone) for the airborne drones that may lie within r m of p.
template <class F>
void for_each_drone_near(const State& st, const Vec2& p, double r, F&& f) {
  st.index.for_each_near(p, r, [&](int id) { f(st.drones[static_cast<std::size_t>(id)]); });
}

/// Adds a point the drone has reached to its trail (points closer than 0.25 m to the last are left out).
inline void note_on_trail(Drone& d, const Vec2& p) {
  if (d.trail.empty() || (d.trail.back() - p).norm() > 0.25) d.trail.push_back(p);
}

/// Total mass of the drone with its payload, kg.
inline double mass(const ScenarioDef& sc, const Drone& d) { return sc.drone.empty_mass + d.view.payload; }

/// Whether the drone is in the air (anything but idle, charging or failed).
inline bool active(Phase p) { return p != Phase::idle && p != Phase::charging && p != Phase::failed; }

}  // namespace autodrone::sim
