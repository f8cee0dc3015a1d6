// Room: metrics. Losses of separation counted once per approach, collisions
// counted and logged, the O(1) counters, the histogram's p99.
#include "metrics.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace autodrone::sim {
namespace {

TEST(Metrics, SeparationLossCountsOncePerApproach) {
  const ScenarioDef sc = test::scenario(test::open_world(3));
  State st(sc);
  // 2 r + clearance = 2 * 0.5 + 1 = 2 m: 1.5 m apart is too close.
  test::put(sc, st, 0, {50, 50}, Phase::cruise);
  test::put(sc, st, 1, {51.5, 50}, Phase::cruise);
  test::put(sc, st, 2, {50, 51}, Phase::cruise, 1);  // as close, but 30 m higher
  check_conflicts(sc, st);
  check_conflicts(sc, st);  // still too close: the same loss
  EXPECT_EQ(st.counters.separation_losses, 1);
  ASSERT_EQ(st.events.size(), 1u);
  EXPECT_EQ(st.events[0].type, EventType::separation_lost);
  EXPECT_EQ(st.events[0].detail, "with drone 1");
  test::put(sc, st, 1, {60, 50}, Phase::cruise);
  check_conflicts(sc, st);
  test::put(sc, st, 1, {51, 50}, Phase::cruise);
  check_conflicts(sc, st);  // a second approach
  EXPECT_EQ(st.counters.separation_losses, 2);
  // On the ground (charging, z = 0) a drone is not in the check.
  Drone& grounded = test::put(sc, st, 1, {51, 50}, Phase::charging);
  grounded.view.altitude = 0;
  st.separated.clear();
  check_conflicts(sc, st);
  EXPECT_EQ(st.counters.separation_losses, 2);
  EXPECT_EQ(st.counters.collisions, 0);  // 1 m apart: discs of 0.5 m touch only in Box2D's plane, and Box2D counts those
}

TEST(Metrics, VerticalPhasesAreInThe3DChecks) {
  const ScenarioDef sc = test::scenario(test::open_world(2, "vertical_separation: 5\n"));
  State st(sc);
  test::put(sc, st, 0, {50, 50}, Phase::cruise, 1);  // cruising at 60 m
  Drone& climbing = test::put(sc, st, 1, {50.6, 50}, Phase::change_layer);
  climbing.view.altitude = 50;  // 10 m below: separated
  check_conflicts(sc, st);
  EXPECT_EQ(st.counters.separation_losses, 0);
  climbing.view.altitude = 56;  // 4 m below: a loss
  check_conflicts(sc, st);
  EXPECT_EQ(st.counters.separation_losses, 1);
  EXPECT_EQ(st.counters.collisions, 0);
  climbing.view.altitude = 59.5;  // discs overlap, 0.5 m apart vertically: Box2D cannot see it, the 3D check does
  check_conflicts(sc, st);
  EXPECT_EQ(st.counters.collisions, 1);
  EXPECT_EQ(st.events.back().type, EventType::collision);
  EXPECT_EQ(st.events.back().detail, "with drone 1 (3D)");
}

TEST(Metrics, BuildingsAndMoversBelowTheirTop) {
  const ScenarioDef sc = test::scenario(
      "world: {width: 200, height: 100, cell: 2}\nmap:\n  polygons:\n    - {box: [60, 40, 80, 60], height: 40}\n"
      "bases:\n  - {position: [10, 50], drones: 1}\nlayers: [30, 60]\n"
      "moving_obstacles:\n  - {name: crane, size: [4, 4], height: 50, route: [[150, 50], [150, 80]], speed: 0}\n");
  State st(sc);
  // Descending 1.2 m from the building's wall: within r + clearance (1.5 m), not touching.
  Drone& d = test::put(sc, st, 0, {58.8, 50}, Phase::descend);
  d.view.altitude = 35;
  check_conflicts(sc, st);
  EXPECT_EQ(st.counters.separation_losses, 1);
  EXPECT_EQ(st.events.back().detail, "with an obstacle");
  d.view.altitude = 45;  // above the roof: clear
  check_conflicts(sc, st);
  d.view.altitude = 20;
  test::put(sc, st, 0, {59.7, 50}, Phase::descend);  // 0.3 m from the wall: its disc is in the building
  check_conflicts(sc, st);
  EXPECT_EQ(st.counters.collisions, 1);
  EXPECT_EQ(st.events.back().detail, "with an obstacle (3D)");
  // The crane: below its top, 1 m from its side.
  test::put(sc, st, 0, {153, 50}, Phase::land);
  d.view.altitude = 20;
  check_conflicts(sc, st);
  EXPECT_EQ(st.events.back().detail, "with moving obstacle crane");
  EXPECT_EQ(st.counters.separation_losses, 3);
}

TEST(Metrics, CollisionsAreCountedAndLogged) {
  const ScenarioDef sc = test::scenario(test::open_world(2));
  State st(sc);
  count_collisions(st, {{0, 1}, {1, -1}});
  EXPECT_EQ(st.counters.collisions, 2);
  ASSERT_EQ(st.events.size(), 2u);
  EXPECT_EQ(st.events[0].detail, "with drone 1");
  EXPECT_EQ(st.events[1].detail, "with an obstacle");
}

TEST(Metrics, HistogramP99IsWithinTwoPercent) {
  PlannerClock clock;
  std::mt19937_64 rng(5);
  std::vector<double> v;
  for (int i = 0; i < 20000; ++i) {
    const double us = std::exp(static_cast<double>(rng() % 10000) / 1000.0);  // 1 us .. 22 ms, log-uniform
    clock.add(us);
    v.push_back(us);
  }
  std::sort(v.begin(), v.end());
  const double exact = v[static_cast<std::size_t>(0.99 * static_cast<double>(v.size()))];
  EXPECT_NEAR(clock.quantile(0.99) / exact, 1.0, 0.02);
  EXPECT_EQ(PlannerClock{}.quantile(0.99), 0.0);
}

TEST(Metrics, CountersDerivePendingAndRates) {
  const ScenarioDef sc = test::scenario(test::open_world(1));
  State st(sc);
  st.counters.orders = 5;
  st.counters.delivered = 2;
  st.counters.delivered_on_time = 1;
  st.counters.rejected = 1;
  st.now = 1800;
  const Counters c = current_counters(st);
  EXPECT_EQ(c.pending, 2);
  EXPECT_DOUBLE_EQ(c.on_time_rate, 0.5);
  EXPECT_DOUBLE_EQ(c.deliveries_per_hour, 4.0);
}

}  // namespace
}  // namespace autodrone::sim
