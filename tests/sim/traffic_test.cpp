// Room: traffic. A threat ahead, a hovering drone's threat, right of way, who
// holds a layer, and when a column is clear of a moving obstacle.
#include "traffic.hpp"

#include "fixtures.hpp"
#include "perception.hpp"

#include <gtest/gtest.h>

namespace autodrone::sim {
namespace {

// A crane 4 x 4 m, 100 m tall, shuttling along y = 50 from x = 120 to x = 60 at 2 m/s.
const char* kCrane = "moving_obstacles:\n  - {size: [4, 4], height: 100, route: [[120, 50], [60, 50]], speed: 2}\n";

TEST(Traffic, AMoverOffItsTrackAheadIsAThreat) {
  const ScenarioDef sc = test::scenario(test::open_world(1, kCrane));
  State st(sc);
  Drone& d = test::put(sc, st, 0, {100, 20}, Phase::cruise);
  // Flying north across the crane's track, just ahead of it.
  test::give_leg(d, {{100, 20}, {100, 90}});
  d.view.velocity = {0, 12};  // cruising: at (100, 44) in 2 s
  st.moving[0].pos = {104, 45};  // the crane comes to where the drone will be in 2 s
  st.moving[0].vel = {0, 0};
  EXPECT_TRUE(threatened(sc, st, d));
  st.moving[0].pos = {64, 50};  // far down its track
  EXPECT_FALSE(threatened(sc, st, d));
}

TEST(Traffic, AHoveringDroneSeesAMoverComing) {
  const ScenarioDef sc = test::scenario(test::open_world(1, kCrane));
  State st(sc);
  const Drone& d = test::put(sc, st, 0, {115, 50}, Phase::perceive);  // on the track, 5 m ahead of the crane
  EXPECT_TRUE(hover_threatened(sc, st, d));
  test::put(sc, st, 0, {115, 80}, Phase::perceive);
  EXPECT_FALSE(hover_threatened(sc, st, d));
}

TEST(Traffic, TheHigherIdGivesWayAtACrossing) {
  const ScenarioDef sc = test::scenario(test::open_world(2));
  State st(sc);
  // Both reach (80, 50) in 1.7 s: a flying east, b flying south.
  Drone& a = test::put(sc, st, 0, {60, 50}, Phase::cruise);
  Drone& b = test::put(sc, st, 1, {80, 70}, Phase::cruise);
  test::give_leg(a, {{60, 50}, {150, 50}});
  test::give_leg(b, {{80, 70}, {80, 10}});
  a.view.velocity = {12, 0};
  b.view.velocity = {0, -12};
  give_way(sc, st, a);
  give_way(sc, st, b);
  EXPECT_TRUE(std::isinf(a.speed_cap)) << a.speed_cap;  // the lower id keeps its way
  EXPECT_LT(b.speed_cap, 12.0) << b.speed_cap;          // the higher one slows for it
}

TEST(Traffic, AWaitingDroneStepsOutOfTheWayOfOneThatGoesBeforeIt) {
  const ScenarioDef sc = test::scenario("world: {width: 200, height: 100, cell: 2}\nmap: {polygons: []}\nbases:\n  - {position: [10, 50], drones: 2}\n"
                                        "perception: {radius: 40, time: 1}\nlayers: [30]\n");
  State st(sc);
  // h hovers, waiting, 8 m ahead of c on c's leg. c has stopped to give way to it.
  Drone& h = test::put(sc, st, 1, {58, 50}, Phase::perceive);
  Drone& c = test::put(sc, st, 0, {50, 50}, Phase::cruise);
  test::give_leg(c, {{50, 50}, {150, 50}});
  c.view.velocity = {0, 0};
  c.speed_cap = 0;
  h.waits = 1;
  c.view.battery_wh = 100;
  h.view.battery_wh = 200;
  // A drone held up behind it is no threat to a hovering drone...
  EXPECT_FALSE(hover_threatened(sc, st, h));
  // ...unless its leg was planned through h after a wait: h steps out of the way.
  c.right_of_way = true;
  EXPECT_TRUE(yields_to(sc, h, c));
  EXPECT_TRUE(hover_threatened(sc, st, h));
  // Not to one that comes after it: h has less charge to spare.
  h.view.battery_wh = 50;
  EXPECT_FALSE(yields_to(sc, h, c));
  EXPECT_FALSE(hover_threatened(sc, st, h));
}

TEST(Traffic, ALayerIsTakenByADroneBesideOrPassing) {
  const ScenarioDef sc = test::scenario(test::open_world(2));
  State st(sc);
  const Drone& d = test::put(sc, st, 0, {50, 50}, Phase::perceive);
  Drone& o = test::put(sc, st, 1, {52, 50}, Phase::cruise, 1);
  EXPECT_TRUE(layer_taken_here(sc, st, d, 1));
  EXPECT_FALSE(layer_taken_here(sc, st, d, 0));
  test::put(sc, st, 1, {90, 50}, Phase::cruise, 1);
  o.view.velocity = {-12, 0};  // 40 m away, passing in about 3 s
  EXPECT_TRUE(layer_taken_here(sc, st, d, 1));
  o.view.velocity = {12, 0};  // leaving
  EXPECT_FALSE(layer_taken_here(sc, st, d, 1));
}

TEST(Traffic, AColumnClearsWhenTheCranePasses) {
  const ScenarioDef sc = test::scenario(test::open_world(1, kCrane));
  State st(sc);
  Drone& d = test::put(sc, st, 0, {110, 50}, Phase::perceive);  // on the track, the crane 10 m away
  EXPECT_FALSE(column_clear(sc, st, d, 20));
  const std::optional<double> from = column_clear_from(sc, st, d.view.position, 20, 600);
  ASSERT_TRUE(from);
  // Its box, grown by r + clearance + 1 = 2.5 m, covers the column from x = 114.5 (2.75 s) to x = 105.5 (7.25 s);
  // it is back only after turning at x = 60 (52.75 s): clear for 20 s from 7.25 s.
  EXPECT_NEAR(*from, 7.25, 0.25);
  test::put(sc, st, 0, {110, 80}, Phase::perceive);
  EXPECT_TRUE(column_clear(sc, st, d, 20));
  EXPECT_EQ(column_clear_from(sc, st, d.view.position, 20, 600), 0.0);
}

}  // namespace
}  // namespace autodrone::sim
