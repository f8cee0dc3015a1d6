#include "autodrone/sim/scenario.hpp"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>

namespace sim = autodrone::sim;

namespace {

const char* kMinimal = R"(
world: {cell: 2}
map:
  rows: |
    ........
    ..##....
    ........
bases:
  - {name: b, position: [1, 1], drones: 2}
orders:
  - {id: a, to: [15, 5], payload: 0.5}
)";

std::string error_of(const std::string& yaml) {
  try {
    sim::parse_scenario(yaml, "t.yaml", ".");
  } catch (const sim::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scenario, MinimalFileHasDefaults) {
  const sim::ScenarioDef s = sim::parse_scenario(kMinimal, "t.yaml", ".");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.map.width(), 8);
  EXPECT_EQ(s.map.height(), 3);
  EXPECT_DOUBLE_EQ(s.map.cell_size(), 2.0);
  EXPECT_TRUE(s.map.blocked(2, 1));
  ASSERT_EQ(s.bases.size(), 1u);
  EXPECT_EQ(s.bases[0].drones, 2);
  ASSERT_EQ(s.orders.size(), 1u);
  EXPECT_EQ(s.orders[0].destination, sim::Vec2(15, 5));
  EXPECT_EQ(s.layers, std::vector<double>{30});
  EXPECT_EQ(s.step_hz, 50);
}

TEST(Scenario, ErrorsNameFileLineColumnAndField) {
  std::string base = kMinimal;
  EXPECT_EQ(error_of(base + "bogus: 1\n"), "t.yaml:12:1: bogus: unknown field (expected one of: name, seed, step_hz, end_time, world, map, bases, "
                                            "drone, perception, layers, layer_choice, planes, clearance, memory, traffic, vertical_separation, orders, order_stream, moving_obstacles, events, expect)");
  EXPECT_EQ(error_of(base + "drone: {cruise_speed: fast}\n"), "t.yaml:12:23: drone.cruise_speed: expected a number, got 'fast'");
  EXPECT_EQ(error_of(base + "layers: [60, 30]\n"), "t.yaml:12:14: layers[1]: altitudes must increase");
  EXPECT_NE(error_of(base + "events:\n  - {time: 5}\n").find("t.yaml:13:5: events[0]: needs exactly one of"), std::string::npos);
  // Found by fuzz-scenario: a key that is a list escaped as yaml-cpp's own exception.
  EXPECT_EQ(error_of(base + "drone: {[1, 2]: 3}\n"), "t.yaml:12:9: drone: a field name must be a plain word, not a list or a mapping");
}

TEST(Scenario, RejectsInconsistentContent) {
  const std::string head = "world: {cell: 2}\nmap:\n  rows: |\n    ........\n    ..##....\n    ........\n";
  EXPECT_NE(error_of(head + "bases:\n  - {position: [5, 3]}\n").find("bases[0].position: is inside an obstacle"), std::string::npos);
  EXPECT_NE(error_of(head + "bases:\n  - {position: [50, 3]}\n").find("is outside the map"), std::string::npos);
  EXPECT_NE(error_of(head + "bases:\n  - {position: [1, 1]}\norders:\n  - {id: a, to: [3, 3]}\n  - {id: a, to: [4, 3]}\n").find("duplicate order id 'a'"),
            std::string::npos);
  EXPECT_NE(error_of(head + "bases:\n  - {position: [1, 1]}\nmoving_obstacles:\n  - {route: [[1, 1], [9, 1]], speed: 9}\n").find("at most a fifth"),
            std::string::npos);
  // Found by fuzz-scenario: a mover 5.6e127 m wide reached the drones' spatial index as a radius.
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [1, 1]}\nmoving_obstacles:\n  - {size: [4, 5e127], route: [[1, 1], [9, 1]]}\n"),
            "t.yaml:10:12: moving_obstacles[0].size: must fit in the map (16 x 6 m)");
  EXPECT_NE(error_of(head + "bases: []\n").find("needs at least one base"), std::string::npos);
  EXPECT_NE(error_of("bases: [\n").find("t.yaml:"), std::string::npos);
  EXPECT_NE(error_of(head + "bases:\n  - {position: [1, 1]}\norders:\n  - {id: a, to: [3, 3], release: 10, deadline: 5}\n").find("before the release"),
            std::string::npos);
}

TEST(Scenario, PointsAtAltitudeAndThePlanes) {
  // A 40 m building at x = 2..6, y = 2..6; layers at 30 and 60 m.
  const std::string head = "world: {width: 20, height: 10, cell: 1}\nmap:\n  polygons:\n    - {box: [2, 2, 6, 6], height: 40}\nlayers: [30, 60]\n";
  const sim::ScenarioDef s = sim::parse_scenario(
      head + "bases:\n  - {position: [4, 4, 40]}\norders:\n  - {id: a, to: [15, 5]}\n  - {id: b, to: [3, 3, 41.5]}\n"
             "layer_choice: planes\nplanes: {max_angle_deg: 20, step_deg: 4}\n", "p.yaml", ".");
  EXPECT_DOUBLE_EQ(s.bases[0].altitude, 40);
  EXPECT_DOUBLE_EQ(s.orders[0].altitude, 0);
  EXPECT_DOUBLE_EQ(s.orders[1].altitude, 41.5);
  EXPECT_EQ(s.layer_choice, sim::LayerChoice::planes);
  EXPECT_DOUBLE_EQ(s.planes.max_angle_deg, 20);
  EXPECT_DOUBLE_EQ(s.planes.step_deg, 4);
  EXPECT_DOUBLE_EQ(s.planes.floor, 30);  // the layers' span by default
  EXPECT_DOUBLE_EQ(s.planes.ceiling, 60);
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [4, 4, 35]}\n"),
            "t.yaml:7:16: bases[0].position: is inside an obstacle (its roof is at 40 m: give the altitude, [x, y, z] with z >= 40)");
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [4, 4]}\n"),
            "t.yaml:7:16: bases[0].position: is inside an obstacle (its roof is at 40 m: give the altitude, [x, y, z] with z >= 40)");
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [1, 1]}\norders:\n  - {id: a, to: [3, 3, 20]}\n"),
            "t.yaml:9:17: orders[0].to: is inside an obstacle (its roof is at 40 m: give the altitude, [x, y, z] with z >= 40)");
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [1, 1]}\norders:\n  - {id: a, to: [3, 3, 60]}\n"),
            "t.yaml:9:17: orders[0].to: altitude 60 m is not below the highest cruise altitude, 60 m");
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [1, 1, -2]}\n"), "t.yaml:7:23: bases[0].position[2]: must be in [0, 10000], got -2");
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [1, 1, 2, 3]}\n"), "t.yaml:7:16: bases[0].position: expected a point [x, y] or [x, y, z] in metres");
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [1, 1]}\nlayer_choice: steepest\n"), "t.yaml:8:15: layer_choice: expected fewest_cells, shortest or planes");
  EXPECT_EQ(error_of(head + "bases:\n  - {position: [1, 1]}\nplanes: {floor: 50, ceiling: 40}\n"), "t.yaml:8:30: planes.ceiling: is below the floor");
}

TEST(Scenario, MapFromPolygonsAndMovingAi) {
  const sim::ScenarioDef s = sim::parse_scenario(
      "world: {width: 20, height: 10, cell: 1}\nmap:\n  polygons:\n    - {box: [2, 2, 5, 6], height: 40}\nbases:\n  - {position: [1, 1]}\n", "p.yaml", ".");
  EXPECT_EQ(s.map.width(), 20);
  EXPECT_TRUE(s.map.blocked(3, 3));
  EXPECT_DOUBLE_EQ(s.map.obstacle_height(3, 3), 40.0);
  EXPECT_FALSE(s.map.blocked(5, 3));
  const sim::ScenarioDef m = sim::parse_scenario("world: {cell: 1}\nmap: {movingai: dao/arena.map}\nbases:\n  - {position: [10.5, 10.5]}\n", "m.yaml",
                                                 AUTODRONE_MAPS_DIR);
  EXPECT_EQ(m.map.width(), 49);
  EXPECT_NE(error_of("world: {cell: 1}\nmap: {movingai: nowhere.map}\nbases:\n  - {position: [1, 1]}\n").find("cannot open"), std::string::npos);
}

TEST(Scenario, BirdsEyePngDarkIsObstacle) {
  // A 6 x 4 image, top row first: a dark block in the middle.
  const std::string dir = testing::TempDir();
  unsigned char px[4 * 6];
  for (int i = 0; i < 24; ++i) px[i] = 230;
  px[1 * 6 + 2] = px[1 * 6 + 3] = px[2 * 6 + 2] = 20;
  ASSERT_NE(stbi_write_png((dir + "/rubble.png").c_str(), 6, 4, 1, px, 6), 0);
  const sim::ScenarioDef s =
      sim::parse_scenario("world: {cell: 5}\nmap: {png: rubble.png, height: 15}\nbases:\n  - {position: [2, 2]}\n", "png.yaml", dir);
  EXPECT_EQ(s.map.width(), 6);
  EXPECT_EQ(s.map.height(), 4);
  EXPECT_DOUBLE_EQ(s.map.cell_size(), 5.0);
  EXPECT_EQ(s.map.blocked_count(), 3u);
  EXPECT_TRUE(s.map.blocked(2, 2));   // image row 1 is map row 2
  EXPECT_TRUE(s.map.blocked(2, 1));
  EXPECT_FALSE(s.map.blocked(3, 1));
  EXPECT_DOUBLE_EQ(s.map.obstacle_height(3, 2), 15.0);
  EXPECT_NE(error_of("world: {cell: 1}\nmap: {png: none.png}\nbases:\n  - {position: [1, 1]}\n").find("cannot read the image"), std::string::npos);
}
