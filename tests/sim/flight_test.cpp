// Room: flight. Phases in and out of the physics world, the controller's
// acceleration limit and arrival, failing with a reason.
#include "flight.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace autodrone::sim {
namespace {

TEST(Flight, OnlyCruiseAndPerceiveAreFlownInThePlane) {
  const ScenarioDef sc = test::scenario(test::open_world(1));
  State st(sc);
  Drone& d = st.drones[0];
  start_phase(st, d, Phase::cruise, 0);
  EXPECT_TRUE(st.physics.drone_enabled(0));
  ASSERT_EQ(st.events.size(), 1u);
  EXPECT_EQ(st.events[0].type, EventType::phase_changed);
  EXPECT_EQ(st.events[0].detail, "idle -> cruise");
  st.physics.set_drone_velocity(0, {3, 0});
  start_phase(st, d, Phase::descend, 10);
  EXPECT_FALSE(st.physics.drone_enabled(0));
  EXPECT_FLOAT_EQ(st.physics.drone_velocity(0).x, 0.0f);
  EXPECT_DOUBLE_EQ(d.phase_until, st.now + 10);
  start_phase(st, d, Phase::descend, 5);
  EXPECT_EQ(st.events.size(), 2u);  // no change of phase, no event
}

TEST(Flight, AcceleratesWithinItsLimitAndArrivesAtTheStop) {
  const ScenarioDef sc = test::scenario(test::open_world(1, "drone: {cruise_speed: 10, acceleration: 2}\n"));
  State st(sc);
  Drone& d = test::put(sc, st, 0, {20, 50}, Phase::cruise);
  test::give_leg(d, {{20, 50}, {40, 50}});
  double last = 0;
  for (int i = 0; i < 2000 && d.view.phase == Phase::cruise; ++i) {
    fly(sc, st, d);
    const Vec2f v = st.physics.drone_velocity(0);
    const double speed = std::hypot(v.x, v.y);
    EXPECT_LE(speed, last + sc.drone.acceleration * st.dt + 1e-4) << "step " << i;
    EXPECT_LE(speed, sc.drone.cruise_speed + 1e-4);
    last = speed;
    st.physics.step(st.dt);
    st.now += st.dt;
    const Vec2f p = st.physics.drone_position(0);
    d.view.position = {p.x, p.y};
  }
  EXPECT_EQ(d.view.phase, Phase::perceive);  // a stop: it looks again there
  ASSERT_EQ(d.stops.size(), 1u);
  EXPECT_NEAR((d.stops[0] - Vec2(40, 50)).norm(), 0, 1e-4);
}

TEST(Flight, FailingRejectsTheOrderWithTheReason) {
  const ScenarioDef sc = test::scenario(test::open_world(1));
  State st(sc);
  OrderDef o;
  o.id = "x";
  o.destination = {100, 50};
  st.orders.emplace_back(o);
  st.orders[0].state = OrderState::assigned;
  Drone& d = test::put(sc, st, 0, {50, 50}, Phase::cruise);
  d.order = 0;
  fail(st, d, "boxed in");
  EXPECT_EQ(d.view.phase, Phase::failed);
  EXPECT_FALSE(st.physics.drone_enabled(0));
  EXPECT_EQ(st.counters.failures, 1);
  EXPECT_EQ(st.counters.rejected, 1);
  EXPECT_EQ(st.orders[0].state, OrderState::rejected);
  EXPECT_EQ(st.orders[0].m.reason, "drone failed: boxed in");
}

TEST(Flight, TakeoffEndsOnTheFirstLayerAndPerceives) {
  const ScenarioDef sc = test::scenario(test::open_world(1));
  State st(sc);
  Drone& d = st.drones[0];
  start_phase(st, d, Phase::takeoff, 10);
  timed_phase_done(sc, st, d);
  EXPECT_EQ(d.view.phase, Phase::perceive);
  EXPECT_DOUBLE_EQ(d.view.altitude, sc.layers[0]);
  EXPECT_EQ(d.layer, 0);
}

TEST(Flight, AChangeOfLayerHoldsShortOfADroneInItsColumn) {
  // Drone 1 descends from 60 m to 30 m; drone 0 hovers at 30 m 0.5 m beside
  // its column. It stops the vertical separation above it and holds; once
  // drone 0 has moved on it descends the rest of the way.
  const ScenarioDef sc = test::scenario(test::open_world(2));
  State st(sc);
  test::put(sc, st, 0, {50.5, 50}, Phase::perceive, 0);
  Drone& d = test::put(sc, st, 1, {50, 50}, Phase::perceive, 1);
  d.layer_before = 1;
  d.layer = 0;
  start_vertical(st, d, Phase::change_layer, 30);
  test::reindex(st);
  double lowest = 60;
  for (int i = 0; i < 2000; ++i) {  // until it has stopped
    ASSERT_FALSE(climb_step(sc, st, d));
    st.now += st.dt;
    lowest = std::min(lowest, d.view.altitude);
    if (d.view.vertical_speed == 0 && d.view.altitude < 59) break;
  }
  EXPECT_GE(lowest, 30 + sc.vertical_separation);
  EXPECT_LT(lowest, 30 + sc.vertical_separation + 0.5);
  EXPECT_EQ(d.view.vertical_speed, 0.0);
  EXPECT_FALSE(d.change_reverted);
  test::put(sc, st, 0, {90, 50}, Phase::perceive, 0);
  bool done = false;
  for (int i = 0; i < 2000 && !done; ++i) done = climb_step(sc, st, d);
  EXPECT_TRUE(done);
  EXPECT_DOUBLE_EQ(d.view.altitude, 30);
}

TEST(Flight, AChangeOfLayerHeldTooLongTurnsBack) {
  // Drone 0 hovers at 30 m in drone 1's column and stays: after holding
  // kColumnHoldSeconds the change turns back to 60 m, and at its end the drone
  // looks again instead of flying the leg planned for 30 m.
  const ScenarioDef sc = test::scenario(test::open_world(2));
  State st(sc);
  test::put(sc, st, 0, {50.5, 50}, Phase::perceive, 0);
  Drone& d = test::put(sc, st, 1, {50, 50}, Phase::perceive, 1);
  d.layer_before = 1;
  d.layer = 0;
  start_vertical(st, d, Phase::change_layer, 30);
  bool done = false;
  for (int i = 0; i < 5000 && !done; ++i) {
    done = climb_step(sc, st, d);
    st.now += st.dt;
  }
  ASSERT_TRUE(done);
  EXPECT_TRUE(d.change_reverted);
  EXPECT_DOUBLE_EQ(d.view.altitude, 60);
  EXPECT_EQ(d.layer, 1);
  timed_phase_done(sc, st, d);
  EXPECT_EQ(d.view.phase, Phase::perceive);
}

}  // namespace
}  // namespace autodrone::sim
