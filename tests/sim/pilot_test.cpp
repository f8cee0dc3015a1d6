// Room: pilot. A leg's status bits and reasons, the greedy stop on the
// window's edge, turning back for the battery, giving up the unreachable.
#include "pilot.hpp"

#include "fixtures.hpp"
#include "perception.hpp"

#include <gtest/gtest.h>

namespace autodrone::sim {
namespace {

// A drone perceiving at (20, 50) in the open world, bound for `goal`.
struct OpenWorldLeg {
  explicit OpenWorldLeg(Vec2 goal) : d(test::put(sc, st, 0, {20, 50}, Phase::perceive)) { d.goal = goal; }
  const ScenarioDef sc = test::scenario(test::open_world(1));
  State st{sc};
  Drone& d;
};

TEST(Pilot, AGoalInTheWindowIsOneLegToTheGoal) {
  OpenWorldLeg w({45, 50});
  const ScenarioDef& sc = w.sc;
  Drone& d = w.d;
  const LegPlan p = leg_toward_goal(sc, w.st, d, 0);
  ASSERT_TRUE(p.status.succeeded()) << p.status.reason();
  EXPECT_TRUE(p.status.has(LegStatus::to_goal));
  EXPECT_FALSE(p.status.has(LegStatus::movers_only));
  EXPECT_NEAR(p.route_m, 25, 1e-9);
  EXPECT_NEAR((p.waypoints.back() - d.goal).norm(), 0, 1e-9);
}

TEST(Pilot, AFarGoalIsALegToTheWindowsEdge) {
  OpenWorldLeg w({180, 50});
  const ScenarioDef& sc = w.sc;
  State& st = w.st;
  Drone& d = w.d;
  const LegPlan p = leg_toward_goal(sc, st, d, 0);
  ASSERT_TRUE(p.status.succeeded());
  EXPECT_FALSE(p.status.has(LegStatus::to_goal));
  const double out = (p.waypoints.back() - d.view.position).norm();
  EXPECT_LT(out, sc.perception_radius);
  EXPECT_GT(out, sc.perception_radius - 5);
  // The greedy stop on the ring heads the same way.
  const LegPlan g = greedy_leg(sc, st, d, 30);
  ASSERT_TRUE(g.status.succeeded());
  EXPECT_FALSE(g.status.has(LegStatus::to_goal));
  EXPECT_GT(g.waypoints.back().x(), d.view.position.x() + 30);
}

TEST(Pilot, NoRouteThroughTheMemoryHasItsBitAndReason) {
  // A wall across the whole 60 m high map at x = 96..104: nothing gets through.
  const ScenarioDef sc = test::scenario(
      "world: {width: 200, height: 60, cell: 2}\nmap:\n  polygons:\n    - {box: [96, 0, 104, 60], height: 100}\n"
      "bases:\n  - {position: [10, 30], drones: 1}\nperception: {radius: 40, time: 1}\n");
  State st(sc);
  Drone& d = test::put(sc, st, 0, {80, 30}, Phase::perceive);
  d.goal = {150, 30};
  // Nothing remembered yet: the unseen is free, so there is a route, but the window sees the wall across it.
  const LegPlan first = leg_toward_goal(sc, st, d, 0);
  EXPECT_FALSE(first.status.has(LegStatus::no_route));
  EXPECT_TRUE(first.status.has(LegStatus::movers_block));
  remember(sc, st, d);  // sees the wall from top to bottom: the memory knows it is closed
  const LegPlan p = leg_toward_goal(sc, st, d, 0);
  EXPECT_FALSE(p.status.succeeded());
  EXPECT_TRUE(p.status.has(LegStatus::failure));
  EXPECT_TRUE(p.status.has(LegStatus::no_route));
  EXPECT_TRUE(std::isinf(p.route_m));
  EXPECT_EQ(p.status.reason(), "no path to the goal through what it has perceived");
}

TEST(Pilot, ReasonsComeFromTheBits) {
  EXPECT_EQ((LegStatus{LegStatus::failure | LegStatus::movers_block, {}}).reason(), "movers block the way out of the window");
  EXPECT_EQ((LegStatus{LegStatus::failure | LegStatus::no_window_exit, {}}).reason(), "no path out of the perceived window");
  EXPECT_EQ((LegStatus{LegStatus::failure | LegStatus::invalid_start, "start (1, 2) is inside an obstacle"}).reason(), "start (1, 2) is inside an obstacle");
  EXPECT_EQ((LegStatus{LegStatus::success, {}}).reason(), "");
}

TEST(Pilot, TurnsBackWhenTheBatteryNoLongerCoversTheMission) {
  const ScenarioDef sc = test::scenario(test::open_world(1));
  State st(sc);
  Drone& d = test::put(sc, st, 0, {100, 50}, Phase::perceive);
  d.goal = {190, 50};
  d.outbound = true;
  d.origin = {10, 50};
  d.flown = 90;
  EXPECT_FALSE(must_turn_back(sc, st, d));  // a full battery
  d.view.battery_wh = sc.drone.reserve * sc.drone.battery_wh + 1.0;
  EXPECT_TRUE(must_turn_back(sc, st, d));
}

TEST(Pilot, WaitsGrowToFourTimesThePerceptionTime) {
  const ScenarioDef sc = test::scenario(test::open_world(1));
  Drone d;
  EXPECT_DOUBLE_EQ(wait_seconds(sc, d), sc.perception_time);
  d.waits = 100;
  EXPECT_DOUBLE_EQ(wait_seconds(sc, d), 4 * sc.perception_time);
}

TEST(Pilot, PlansFromAPointTheCellInflationCountsInsideTheClearance) {
  // A box at x = 100..110. The drone stands just inside the first cell the
  // inflation blocks (whole cells), yet a clearance away from the box: it
  // must be able to plan from there (a stop on the edge of the inflated region).
  const ScenarioDef sc = test::scenario(test::boxes_world(200, 100, {{100, 0, 110, 60}}, "  - {position: [10, 50], drones: 1}\n"));
  State st(sc);
  const double p = st.truth.cell_size() / st.refine, r = sc.drone.radius + sc.clearance;
  Drone& d = test::put(sc, st, 0, {80, 30}, Phase::perceive);
  d.goal = {150, 80};
  remember(sc, st, d);
  const planner::Grid& g = memory(sc, st, d, 0).search_grid();
  const int row = static_cast<int>(30 / p);
  int ix = static_cast<int>(100 / p) - 1;
  while (g.blocked(ix, row)) --ix;  // the last free cell left of the inflated box
  const Vec2 at((ix + 1) * p + 1e-9, 30);
  ASSERT_GE(100 - at.x(), r - 1e-6);  // clear of the box by the clearance
  test::put(sc, st, 0, at, Phase::perceive);
  EXPECT_FALSE(memory(sc, st, d, 0).plan(at, d.goal).found());  // the planner alone refuses it
  const LegPlan leg = leg_toward_goal(sc, st, d, 0);
  ASSERT_TRUE(leg.status.succeeded()) << leg.status.reason();
  EXPECT_NEAR((leg.waypoints.front() - at).norm(), 0, 1e-12);  // flown out from where it is
}

TEST(Pilot, GoesHomeByTheWayItCame) {
  // The trail: out along y = 50 to x = 150, then north to (150, 90). Homebound
  // by it from there with a 40 m window: the first leg goes back along the
  // trail's last segment to the window's edge, and the trail is cut there.
  OpenWorldLeg w({10, 50});
  Drone& d = w.d;
  test::put(w.sc, w.st, 0, {150, 90}, Phase::perceive);
  d.outbound = false;
  d.retrace = true;
  d.trail = {{10, 50}, {80, 50}, {150, 50}, {150, 90}};
  const LegPlan leg = leg_back_along_trail(w.sc, w.st, d);
  ASSERT_TRUE(leg.status.succeeded()) << leg.status.reason();
  EXPECT_FALSE(leg.status.has(LegStatus::to_goal));
  const Vec2 end = leg.waypoints.back();
  EXPECT_NEAR(end.x(), 150, 1e-6);  // on the flown segment back south
  EXPECT_LT(end.y(), 60);
  EXPECT_GT(end.y(), 50);
  ASSERT_EQ(d.trail.size(), 4u);
  EXPECT_NEAR((d.trail.back() - end).norm(), 0, 1e-6);
  // The rest of the way is the trail from there: 40 m south... then 140 m west.
  EXPECT_NEAR(leg.route_m, (end - Vec2(150, 90)).norm() + (end.y() - 50) + 140, 1e-6);
  // From the corner the trail back west is in the window as far as its edge.
  test::put(w.sc, w.st, 0, {150, 50}, Phase::perceive);
  d.trail = {{10, 50}, {80, 50}, {150, 50}};
  const LegPlan west = leg_back_along_trail(w.sc, w.st, d);
  ASSERT_TRUE(west.status.succeeded());
  EXPECT_NEAR(west.waypoints.back().y(), 50, 1e-6);
  EXPECT_GT(150 - west.waypoints.back().x(), 30);
  // Within the window of home, the leg ends at home.
  test::put(w.sc, w.st, 0, {40, 50}, Phase::perceive);
  d.trail = {{10, 50}, {40, 50}};
  const LegPlan last = leg_back_along_trail(w.sc, w.st, d);
  ASSERT_TRUE(last.status.succeeded());
  EXPECT_TRUE(last.status.has(LegStatus::to_goal));
  EXPECT_NEAR((last.waypoints.back() - Vec2(10, 50)).norm(), 0, 1e-6);
}

}  // namespace
}  // namespace autodrone::sim
