#pragma once
// Tiny inline worlds for the rooms' tests: a scenario from YAML, a state
// built from it, and drones put where a test needs them.
#include "state.hpp"

#include "autodrone/sim/scenario.hpp"

#include <array>
#include <initializer_list>
#include <string>

namespace autodrone::sim::test {

/// A scenario from inline YAML (maps resolve against the shipped maps).
inline ScenarioDef scenario(const std::string& yaml) { return parse_scenario(yaml, "inline.yaml", AUTODRONE_MAPS_DIR); }

/// An open 200 m x 100 m world at 2 m with one base at (10, 50) and `drones` drones.
inline std::string open_world(int drones = 2, const std::string& extra = "") {
  return "world: {width: 200, height: 100, cell: 2}\nmap: {polygons: []}\nbases:\n  - {name: b0, position: [10, 50], drones: " +
         std::to_string(drones) + "}\nperception: {radius: 40, time: 1}\nlayers: [30, 60]\n" + extra;
}

/// A world of width x height m at 2 m with 100 m tall boxes [x0, y0, x1, y1] (m) and the given bases' YAML.
inline std::string boxes_world(double width, double height, std::initializer_list<std::array<double, 4>> boxes, const std::string& bases) {
  std::string y = "world: {width: " + std::to_string(width) + ", height: " + std::to_string(height) + ", cell: 2}\nmap: {polygons: [";
  for (const auto& b : boxes)
    y += "{box: [" + std::to_string(b[0]) + ", " + std::to_string(b[1]) + ", " + std::to_string(b[2]) + ", " + std::to_string(b[3]) + "], height: 100}, ";
  return y + "]}\nbases:\n" + bases + "perception: {radius: 40, time: 1}\n";
}

/// Re-indexes the airborne drones (as the step does before its checks).
inline void reindex(State& st) {
  st.index.rebuild(
      st.drones.size(), [&](std::size_t i) { return active(st.drones[i].view.phase); }, [&](std::size_t i) { return st.drones[i].view.position; });
}

/// Puts drone `id` at p (m) in phase `ph` on `layer`, its body enabled for the
/// phases flown in the plane (cruise, perceive), and re-indexes.
inline Drone& put(const ScenarioDef& sc, State& st, int id, Vec2 p, Phase ph, int layer = 0) {
  Drone& d = st.drones[static_cast<std::size_t>(id)];
  d.view.position = p;
  d.view.phase = ph;
  d.layer = layer;
  d.view.altitude = sc.layers[static_cast<std::size_t>(layer)];
  st.physics.place_drone(id, p);
  st.physics.set_drone_layer(id, layer);
  st.physics.set_drone_enabled(id, ph == Phase::cruise || ph == Phase::perceive);
  reindex(st);
  return d;
}

/// Gives drone d a leg to fly: cruising along `points` (its position first).
inline void give_leg(Drone& d, std::vector<Vec2> points, bool final_leg = false) {
  d.waypoints = std::move(points);
  d.next_index = 1;
  d.final_leg = final_leg;
}

}  // namespace autodrone::sim::test
