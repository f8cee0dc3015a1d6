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
  test::put(sc, st, 2, {50, 51}, Phase::cruise, 1);  // as close, but on the other layer
  check_separation(sc, st);
  check_separation(sc, st);  // still too close: the same loss
  EXPECT_EQ(st.counters.separation_losses, 1);
  ASSERT_EQ(st.events.size(), 1u);
  EXPECT_EQ(st.events[0].type, EventType::separation_lost);
  EXPECT_EQ(st.events[0].detail, "with drone 1");
  test::put(sc, st, 1, {60, 50}, Phase::cruise);
  check_separation(sc, st);
  test::put(sc, st, 1, {51, 50}, Phase::cruise);
  check_separation(sc, st);  // a second approach
  EXPECT_EQ(st.counters.separation_losses, 2);
  // A drone on the ground (its body out of the world) is not in the check.
  test::put(sc, st, 1, {51, 50}, Phase::charging);
  st.separated.clear();
  check_separation(sc, st);
  EXPECT_EQ(st.counters.separation_losses, 2);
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
