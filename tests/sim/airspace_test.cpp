// Room: airspace. Merged boxes with their heights, free and clear points,
// where a plan can start, the one check of an area, and additions that wait
// for drones or make them brake.
#include "airspace.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace autodrone::sim {
namespace {

// Two roofs, 45 m and 25 m, and an open 200 m x 100 m world around them.
const std::string kRoofs = test::boxes_world(200, 100, {}, "  - {position: [10, 50], drones: 2}\n") +
                           "layers: [30, 60]\n";

ScenarioDef roofs() {
  ScenarioDef sc = test::scenario(kRoofs);
  sc.map.add_polygon({{{60, 40}, {80, 40}, {80, 60}, {60, 60}}, 45});
  sc.map.add_polygon({{{120, 40}, {140, 40}, {140, 60}, {120, 60}}, 25});
  return sc;
}

planner::Polygon box(double x0, double y0, double x1, double y1, double h) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, h}; }

TEST(Airspace, StaticsAreMergedBoxesWithTheirHeights) {
  const ScenarioDef sc = roofs();
  State st(sc);
  ASSERT_EQ(st.static_rects.size(), 2u);  // each roof is one rectangle
  EXPECT_DOUBLE_EQ(st.static_rects[0].height_m, 45);
  EXPECT_DOUBLE_EQ(st.static_rects[1].height_m, 25);
  EXPECT_DOUBLE_EQ(st.static_rects[0].points[0].x(), 60);
  EXPECT_DOUBLE_EQ(st.static_rects[0].points[2].y(), 60);
}

TEST(Airspace, FreeClearAndWhereAPlanCanStart) {
  const ScenarioDef sc = roofs();
  State st(sc);
  EXPECT_FALSE(ground_free(st, {70, 50}));
  EXPECT_TRUE(ground_free(st, {90, 50}));
  EXPECT_FALSE(clear_of_obstacles(st, {81, 50}, 2.0));  // 1 m from the roof's side
  EXPECT_TRUE(clear_of_obstacles(st, {83, 50}, 2.0));
  EXPECT_FALSE(clear_of_obstacles(st, {1, 50}, 2.0));   // the map's edge
  // r + clearance = 1.5 m: beside the 45 m roof a plan cannot start at 30 m, but can at 60 m.
  Drone& d = test::put(sc, st, 0, {81, 50}, Phase::perceive);
  EXPECT_FALSE(can_start(sc, st, d, 30));
  EXPECT_TRUE(can_start(sc, st, d, 60));
}

TEST(Airspace, TheOneCheckOfAnArea) {
  const ScenarioDef sc = roofs();
  State st(sc);
  EXPECT_FALSE(check_area(st, box(10, 10, 20, 20, 30), true));
  EXPECT_EQ(*check_area(st, {{{10, 10}, {20, 20}}, 30}, true), "polygon needs at least 3 points");
  EXPECT_EQ(*check_area(st, box(10, 10, NAN, 20, 30), true), "a polygon point is not finite");
  EXPECT_EQ(*check_area(st, box(10, 10, 20, 20, -5), true), "height_m must be a finite number > 0");
  EXPECT_FALSE(check_area(st, box(10, 10, 20, 20, NAN), false));  // freeing: the height is not used
  EXPECT_EQ(*check_area(st, box(300, 300, 310, 310, 30), true), "the polygon covers no cell of the map");
}

TEST(Airspace, AnAdditionWaitsForTheDroneUnderIt) {
  const ScenarioDef sc = roofs();
  State st(sc);
  test::put(sc, st, 0, {30, 50}, Phase::perceive);  // hovering at 30 m
  change_area(sc, st, box(26, 46, 34, 54, 50), true, "test");
  EXPECT_EQ(st.deferred.size(), 1u);
  EXPECT_EQ(st.map_version, 0u);
  EXPECT_TRUE(ground_free(st, {30, 50}));
  test::put(sc, st, 0, {10, 10}, Phase::perceive);  // moved on
  apply_deferred_additions(sc, st);
  EXPECT_TRUE(st.deferred.empty());
  EXPECT_EQ(st.map_version, 1u);
  EXPECT_FALSE(ground_free(st, {30, 50}));
  ASSERT_FALSE(st.events.empty());
  EXPECT_EQ(st.events.back().type, EventType::obstacle_added);
}

TEST(Airspace, AnAdditionAheadWaitsUntilTheDroneCanStopThenMakesItBrake) {
  const ScenarioDef sc = roofs();
  State st(sc);
  Drone& d = test::put(sc, st, 0, {20, 80}, Phase::cruise);
  test::give_leg(d, {{20, 80}, {180, 80}});
  d.view.velocity = {12, 0};  // stopping distance 12 m at 6 m/s^2, plus 12 m for a second
  change_area(sc, st, box(40, 75, 44, 85, 50), true, "near");  // 20 m ahead: too close to stop short of it
  EXPECT_EQ(st.deferred.size(), 1u);
  change_area(sc, st, box(150, 75, 154, 85, 50), true, "far");  // 130 m ahead: applied
  EXPECT_EQ(st.map_version, 1u);
  EXPECT_TRUE(d.braking);
  EXPECT_EQ(st.events.back().detail, "obstacle added ahead");
  // A lower one (below its 30 m) does not concern it.
  Drone& other = test::put(sc, st, 1, {20, 20}, Phase::cruise);
  test::give_leg(other, {{20, 20}, {180, 20}});
  change_area(sc, st, box(150, 15, 154, 25, 20), true, "low");
  EXPECT_FALSE(other.braking);
}

}  // namespace
}  // namespace autodrone::sim
