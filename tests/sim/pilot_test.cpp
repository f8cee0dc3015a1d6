// Room: pilot. A leg's status bits and reasons, the greedy stop on the
// window's edge, turning back for the battery, giving up the unreachable.
#include "pilot.hpp"

#include "fixtures.hpp"
#include "perception.hpp"

#include <gtest/gtest.h>

#include <algorithm>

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

// layer_choice planes in the open world: a drone at 30 m bound for a drop
// point in the air at 50 m (a balcony) 160 m east.
struct PlaneLeg {
  explicit PlaneLeg(int drones = 1) : sc(test::scenario(test::open_world(drones, "layer_choice: planes\n"))), st(sc), d(test::put(sc, st, 0, {20, 50}, Phase::perceive)) {
    OrderDef o;
    o.id = "balcony";
    o.destination = {180, 50};
    o.altitude = 50;
    st.orders.emplace_back(o);
    d.order = 0;
    d.outbound = true;
    d.goal = o.destination;
  }
  const ScenarioDef sc;
  State st;
  Drone& d;
};

TEST(Pilot, APlaneLegRisesInProportionToTheWayCovered) {
  PlaneLeg w;
  const LegPlan leg = plane_leg(w.sc, w.st, w.d);
  ASSERT_TRUE(leg.status.succeeded()) << leg.status.reason();
  EXPECT_FALSE(leg.status.has(LegStatus::to_goal));
  ASSERT_EQ(leg.waypoints.size(), 2u);  // the open world: straight
  ASSERT_EQ(leg.z.size(), 2u);
  EXPECT_DOUBLE_EQ(leg.z.front(), 30);
  // Its share of the way to the approach altitude (50 m + radius 0.5 + clearance 1 + 1 m).
  const double covered = (leg.waypoints.back() - leg.waypoints.front()).norm();
  EXPECT_NEAR(leg.z.back(), 30 + (52.5 - 30) * covered / 160, 1e-6);
  EXPECT_NEAR(leg.route_m, 160, 1e-6);
}

TEST(Pilot, APlaneLegKeepsClearOfAnotherDronesLeg) {
  PlaneLeg w(2);
  // Another drone hovering on the way, at the plane's altitude there.
  Drone& o = test::put(w.sc, w.st, 1, {40, 50}, Phase::perceive);
  o.view.altitude = 31;
  const LegPlan leg = plane_leg(w.sc, w.st, w.d);
  ASSERT_TRUE(leg.status.succeeded()) << leg.status.reason();
  EXPECT_GT(leg.waypoints.size(), 2u);  // round it
  double closest = 1e9;
  for (std::size_t k = 0; k + 1 < leg.waypoints.size(); ++k) {
    const Vec2 a = leg.waypoints[k], b = leg.waypoints[k + 1], u = b - a;
    const double t = std::clamp((o.view.position - a).dot(u) / u.squaredNorm(), 0.0, 1.0);
    closest = std::min(closest, (a + t * u - o.view.position).norm());
  }
  EXPECT_GT(closest, 2 * (w.sc.drone.radius + w.sc.clearance));
  // Far above the plane, it is no obstacle: straight again.
  o.view.altitude = 59;
  EXPECT_EQ(plane_leg(w.sc, w.st, w.d).waypoints.size(), 2u);
}

TEST(Pilot, OffTheLayersItWaitsForTheColumnBeforeChangingToALayer) {
  // A drone at 45 m (a plane leg ended there) right over its goal: no plane
  // holds a leg, so it changes to a layer. Drones hover beside it at 30 m and
  // at 60 m: neither layer is open, so it hovers and looks again.
  const ScenarioDef sc = test::scenario(test::open_world(3, "layer_choice: planes\n"));
  State st(sc);
  Drone& d = test::put(sc, st, 0, {20, 50}, Phase::perceive);
  d.view.altitude = 45;
  d.outbound = false;
  d.goal = {20, 50};
  test::put(sc, st, 1, {22, 50}, Phase::perceive, 0);
  Drone& high = test::put(sc, st, 2, {22, 51}, Phase::perceive, 1);
  perceive_and_plan(sc, st, d);
  EXPECT_EQ(d.view.phase, Phase::perceive);
  EXPECT_DOUBLE_EQ(d.view.altitude, 45);
  ASSERT_FALSE(st.events.empty());
  EXPECT_EQ(st.events.back().detail, "waiting for the column to clear before changing to a layer");
  // The drone at 60 m gone: it changes to 60 m.
  test::put(sc, st, 2, {150, 20}, Phase::perceive, 1);
  (void)high;
  st.events.clear();
  perceive_and_plan(sc, st, d);
  EXPECT_EQ(d.view.phase, Phase::change_layer);
  EXPECT_DOUBLE_EQ(d.z_target, 60);
}

}  // namespace
}  // namespace autodrone::sim
