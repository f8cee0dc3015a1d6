#pragma once
// A scenario: the world, the fleet, the orders and what must hold at the end.
// Loaded from YAML (schema: docs/scenarios.md). Units: metres, seconds,
// kilograms, watts, watt-hours; positions in the world frame (origin at the
// map's lower-left corner).

#include "autodrone/planner/grid.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace autodrone::sim {

using planner::Vec2;

/// A bad scenario file. what() reads "file:line:column: field: reason".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DroneDef {
  double cruise_speed = 12.0;    ///< m/s
  double acceleration = 3.0;     ///< m/s^2
  double climb_rate = 3.0;       ///< m/s
  double descent_rate = 2.0;     ///< m/s
  double yaw_rate = 90.0;        ///< deg/s: a turn of angle a at a waypoint takes at least a / yaw_rate
  double radius = 0.5;           ///< m
  double empty_mass = 2.0;       ///< kg, frame and battery
  double max_payload = 2.0;      ///< kg
  double battery_wh = 250.0;     ///< usable capacity, Wh
  double reserve = 0.2;          ///< fraction of capacity kept in reserve
  double charge_w = 500.0;       ///< charging power at a base, W
};

struct BaseDef {
  std::string name;
  Vec2 position;
  int drones = 1;
  int chargers = 1;  ///< drones that can charge at once (default: one per drone)
  double altitude = 0;  ///< m, the pad's: 0 on the ground, at or above the roof on a building
};

struct OrderDef {
  std::string id;
  Vec2 destination;
  double payload = 0.5;          ///< kg
  double release = 0.0;          ///< s
  std::optional<double> deadline;  ///< s, absolute sim time
  int priority = 0;
  double altitude = 0;           ///< m, the drop point's: 0 on the ground, at or above the roof on a building
};

/// Orders drawn at random: a Poisson stream over a time span, destinations
/// uniform over free cells of the map, payloads uniform in a range.
struct OrderStreamDef {
  int count = 0;
  double rate_per_hour = 60;
  double start = 0;
  double payload_min = 0.2, payload_max = 1.5;
  std::optional<double> deadline_after;  ///< s after release
};

struct MovingObstacleDef {
  std::string name;
  double width = 4, depth = 4;   ///< m, an axis-aligned box
  double height = 1e9;           ///< m
  std::vector<Vec2> route;       ///< waypoints, at least 2
  double speed = 1.0;            ///< m/s
  bool loop = false;             ///< loop the route, else back and forth
};

/// close_base: the base launches nothing more, and its drones in the air go
/// home to the nearest open base instead; open_base undoes it.
enum class TimedEventKind { add_obstacle, remove_obstacle, add_order, fail_drone, close_base, open_base };

struct TimedEventDef {
  double time = 0;
  TimedEventKind kind = TimedEventKind::add_obstacle;
  planner::Polygon polygon;      ///< add_obstacle / remove_obstacle: the area
  OrderDef order;                ///< add_order
  int drone = -1;                ///< fail_drone
  int base = -1;                 ///< close_base / open_base: index into bases
};

/// What must hold when the run ends; unset fields are not checked.
struct ExpectDef {
  bool all_delivered = false;
  std::optional<int> max_collisions;
  std::optional<int> max_separation_losses;
  std::optional<int> max_failures;            ///< drones failed on their own (battery empty, no path); injected failures excluded
  std::optional<double> min_on_time_rate;
  std::optional<double> max_greedy_ratio;
  std::optional<int> min_delivered;
  bool all_settled = false;                   ///< every order delivered or rejected with a reason
  std::optional<double> min_real_time_factor; ///< sim time / wall time of the whole run (a runner's figure)
  std::optional<double> max_memory_mb;        ///< peak resident memory of the run (a runner's figure)
};

/// How a drone picks its altitude at a stop (docs/simulation.md, Altitude).
enum class LayerChoice {
  fewest_cells,  ///< the paper's heuristic: the layer whose window has the fewest obstacle cells
  shortest,      ///< plan every layer, take the shortest way (the climb counted)
  planes,        ///< the paper's alternative: rotated planes through here and the next stop, the shortest in 3D
};

/// The rotated planes of layer_choice: planes.
struct PlanesDef {
  double max_angle_deg = 30;  ///< rotation about the line S-D, both ways
  double step_deg = 5;        ///< between planes
  double floor = -1;          ///< m, lowest altitude a plane may run at (< 0: the lowest layer)
  double ceiling = -1;        ///< m, highest (< 0: the highest layer)
};

struct ScenarioDef {
  std::string name;
  std::filesystem::path source;  ///< the file it came from
  planner::Grid map;             ///< static obstacles with heights
  std::vector<BaseDef> bases;
  DroneDef drone;
  std::vector<OrderDef> orders;
  OrderStreamDef order_stream;
  std::vector<MovingObstacleDef> moving;
  std::vector<TimedEventDef> events;
  double perception_radius = 60;  ///< m
  double perception_time = 2;     ///< s spent climbing and capturing at each stop
  double perception_cell = 0;     ///< m; 0: the map's precision, refined up to 4x to fit the clearance
  std::vector<double> layers{30}; ///< cruise altitudes, m
  LayerChoice layer_choice = LayerChoice::fewest_cells;
  PlanesDef planes;               ///< for layer_choice planes (floor and ceiling resolved at load)
  double clearance = 1.0;         ///< m kept from obstacles, beyond the drone's radius
  bool fleet_memory = false;      ///< drones share what they perceive (memory: fleet), else each keeps its own
  double memory_forget_after = 600;  ///< s: a blockage not seen for this long is tried again when no way through the memory exists
  bool avoidance = true;          ///< traffic: avoid (give way, brake for threats, evade, hold columns); none: fly the plans blind
  double vertical_separation = 5; ///< m: two drones closer than the horizontal separation lose it while this close vertically
  double step_hz = 50;
  std::uint64_t seed = 1;
  double end_time = 3600;         ///< s; the run also ends when every order is settled
  ExpectDef expect;
};

/// Loads a scenario file. Throws ScenarioError naming file, line, column, field.
ScenarioDef load_scenario(const std::filesystem::path& file);
/// Parses scenario YAML; relative map paths resolve against `base_dir`.
ScenarioDef parse_scenario(const std::string& text, const std::string& source, const std::filesystem::path& base_dir);

}  // namespace autodrone::sim
