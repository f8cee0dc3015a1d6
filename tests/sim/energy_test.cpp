// Room: energy. The power model against hand arithmetic, the drain and charge of a step.
#include "energy.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

namespace autodrone::sim {
namespace {

TEST(Energy, HoverAndClimbPowerByHand) {
  // 2 kg: 2^1.5 sqrt(9.81^3 / (2 * 1.204 * 0.0064 * 6)) = 285.795 W; climbing at 3 m/s adds 2 * 9.81 * 3 / 0.7 = 84.086 W.
  EXPECT_NEAR(hover_power_w(2.0), 285.795, 1e-3);
  EXPECT_NEAR(climb_power_w(2.0, 3.0), 369.881, 1e-3);
  // Power grows with the mass to the power 1.5.
  EXPECT_NEAR(hover_power_w(8.0) / hover_power_w(2.0), 8.0, 1e-9);
}

TEST(Energy, FlightCountsTheStops) {
  ScenarioDef sc;
  sc.drone.cruise_speed = 12;
  sc.drone.acceleration = 3;
  sc.perception_radius = 60;
  sc.perception_time = 2;
  // 1 000 m: 83.3 s of flight and 1000 / 48 stops of 2 s + 12 / 3 s each = 208.33 s at 285.795 W.
  EXPECT_NEAR(flight_wh(sc, 1000, 2.0), 16.5391, 1e-4);
  EXPECT_GT(round_trip_wh(sc, 1000, 1.0), 2 * flight_wh(sc, 1000 * 1.4, 2.0));  // out loaded, back empty, climbs, margins
}

TEST(Energy, DrainChargeAndEmpty) {
  const ScenarioDef sc = test::scenario(test::open_world(1, "drone: {battery_wh: 100, charge_w: 360}\n"));
  State st(sc);
  Drone& d = test::put(sc, st, 0, {50, 50}, Phase::cruise);
  const double before = d.view.battery_wh;
  drain(sc, st, d);
  EXPECT_NEAR(before - d.view.battery_wh, hover_power_w(sc.drone.empty_mass) * st.dt / 3600, 1e-12);
  EXPECT_DOUBLE_EQ(d.busy_time, st.dt);
  // The fleet's counter holds what every battery gave, and charging does not take it back.
  EXPECT_NEAR(st.counters.energy_wh, before - d.view.battery_wh, 1e-12);
  const double drawn = st.counters.energy_wh;
  // On a charger: 360 W for one step of 1/50 s is 0.002 Wh.
  d.view.phase = Phase::charging;
  d.on_charger = true;
  d.view.battery_wh = 50;
  drain(sc, st, d);
  EXPECT_NEAR(d.view.battery_wh, 50.002, 1e-12);
  EXPECT_EQ(st.counters.energy_wh, drawn);
  // Empty in flight: the drone fails, once, and says why.
  d.view.phase = Phase::cruise;
  d.view.battery_wh = 1e-6;
  drain(sc, st, d);
  EXPECT_EQ(d.view.phase, Phase::failed);
  EXPECT_EQ(st.counters.failures, 1);
  ASSERT_FALSE(st.events.empty());
  EXPECT_EQ(st.events[0].type, EventType::failure);
  EXPECT_EQ(st.events[0].detail, "battery empty");
}

}  // namespace
}  // namespace autodrone::sim
