// Room: flight. Phases in and out of the physics world, the controller's
// acceleration limit and arrival, failing with a reason.
#include "flight.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace autodrone::sim
