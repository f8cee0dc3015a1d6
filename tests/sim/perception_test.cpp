// Room: perception. The window (the disc perceived, obstacles by height),
// what is remembered, and where a cruising drone will be.
#include "perception.hpp"

#include "fixtures.hpp"

#include <gtest/gtest.h>

namespace autodrone::sim {
namespace {

// A 40 x 4 m roof of 45 m at x = 60..100, y = 48..52, next to the drone.
const char* kRoof = "    - {box: [60, 48, 100, 52], height: 45}\n";

ScenarioDef roof_world() {
  return test::scenario(std::string("world: {width: 200, height: 100, cell: 2}\nmap:\n  polygons:\n") + kRoof +
                        "bases:\n  - {position: [10, 50], drones: 1}\nperception: {radius: 30, time: 1}\nlayers: [30, 60]\nclearance: 0.5\n");
}

TEST(Perception, WindowSeesTheDiscAndObstaclesTallerThanTheLayer) {
  const ScenarioDef sc = roof_world();
  State st(sc);
  const Drone& d = test::put(sc, st, 0, {50, 50}, Phase::perceive);
  const Window low = perceive(sc, st, d, 30), high = perceive(sc, st, d, 60);
  const double p = low.grid.cell_size();
  auto blocked_at = [&](const Window& w, Vec2 q) {
    const Vec2 l = q - w.origin;
    return w.grid.blocked(static_cast<int>(l.x() / p), static_cast<int>(l.y() / p));
  };
  EXPECT_TRUE(blocked_at(low, {65, 50}));    // the roof, 15 m away, is above 30 m
  EXPECT_FALSE(blocked_at(high, {65, 50}));  // and below 60 m
  EXPECT_FALSE(blocked_at(low, {40, 50}));   // free and within 30 m
  EXPECT_TRUE(blocked_at(low, {50 + 29, 50 + 29}));  // in the window's square, outside the disc: unknown
  EXPECT_GT(low.blocked, 0);
  EXPECT_EQ(high.blocked, 0);
}

TEST(Perception, RememberCountsPerLayerAndUpdatesTheMemory) {
  const ScenarioDef sc = roof_world();
  State st(sc);
  Drone& d = test::put(sc, st, 0, {50, 50}, Phase::perceive);
  EXPECT_FALSE(memory(sc, st, d, 0).grid().blocked(static_cast<int>(65 / (2.0 / st.refine)), static_cast<int>(50 / (2.0 / st.refine))));
  const std::vector<int> counts = remember(sc, st, d);
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_GT(counts[0], 0);
  EXPECT_EQ(counts[1], 0);
  const double q = 2.0 / st.refine;
  EXPECT_TRUE(memory(sc, st, d, 0).grid().blocked(static_cast<int>(65 / q), static_cast<int>(50 / q)));
  // The far end of the roof (95 m) lies beyond the 30 m radius: not seen, so free in the memory.
  EXPECT_FALSE(memory(sc, st, d, 0).grid().blocked(static_cast<int>(95 / q), static_cast<int>(50 / q)));
  EXPECT_EQ(remember(sc, st, d), counts);  // from the same place: the same
}

TEST(Perception, CruisingDronePredictedAlongItsLeg) {
  const ScenarioDef sc = test::scenario(test::open_world(1, "drone: {cruise_speed: 10, acceleration: 2}\n"));
  State st(sc);
  Drone& d = test::put(sc, st, 0, {20, 50}, Phase::cruise);
  test::give_leg(d, {{20, 50}, {60, 50}, {60, 90}});
  d.view.velocity = {0, 0};
  // From rest at 2 m/s^2: 1 s gives 1 m, 5 s reaches cruise after 25 m, 6 s is 35 m along.
  EXPECT_NEAR((drone_position_after(sc, d, 1) - Vec2(21, 50)).norm(), 0, 1e-9);
  EXPECT_NEAR((drone_position_after(sc, d, 6) - Vec2(55, 50)).norm(), 0, 1e-9);
  // Round the corner, and stopped at the leg's end.
  EXPECT_NEAR((drone_position_after(sc, d, 7) - Vec2(60, 55)).norm(), 0, 1e-9);
  EXPECT_NEAR((drone_position_after(sc, d, 100) - Vec2(60, 90)).norm(), 0, 1e-9);
  d.view.phase = Phase::perceive;
  EXPECT_EQ(drone_position_after(sc, d, 5), d.view.position);  // hovering stays
}

TEST(Perception, MoversTallerThanTheAltitudeAndDronesOnTheLayer) {
  const ScenarioDef sc = test::scenario(test::open_world(3, "moving_obstacles:\n  - {size: [4, 4], height: 40, route: [[80, 50], [80, 80]], speed: 1}\n"));
  State st(sc);
  const Drone& d = test::put(sc, st, 0, {50, 50}, Phase::perceive);
  test::put(sc, st, 1, {60, 50}, Phase::cruise);     // same layer
  test::put(sc, st, 2, {60, 52}, Phase::cruise, 1);  // another layer
  const std::vector<Mover> at30 = movers_for(sc, st, d, 30, 100);
  ASSERT_EQ(at30.size(), 2u);  // the 40 m mover and drone 1
  EXPECT_NE(at30[0].moving, nullptr);
  EXPECT_EQ(at30[1].drone->view.id, 1);
  const std::vector<Mover> at60 = movers_for(sc, st, d, 60, 100);
  ASSERT_EQ(at60.size(), 1u);  // drone 2 only: the mover is lower
  EXPECT_EQ(at60[0].drone->view.id, 2);
}

TEST(Perception, OfTwoWaitingDronesOnePlansThroughTheOther) {
  const std::string one_layer = "world: {width: 200, height: 100, cell: 2}\nmap: {polygons: []}\nbases:\n  - {position: [10, 50], drones: 3}\n"
                                "perception: {radius: 40, time: 1}\nlayers: [30]\n";
  const ScenarioDef sc = test::scenario(one_layer);
  State st(sc);
  Drone& a = test::put(sc, st, 0, {50, 50}, Phase::perceive);
  Drone& b = test::put(sc, st, 1, {70, 50}, Phase::perceive);
  Drone& c = test::put(sc, st, 2, {50, 70}, Phase::perceive);
  a.view.battery_wh = 100;
  b.view.battery_wh = 200;
  c.view.battery_wh = 50;
  auto blocked_at = [&](const Window& w, Vec2 q) {
    const double p = w.grid.cell_size();
    const Vec2 l = q - w.origin;
    return w.grid.blocked(static_cast<int>(l.x() / p), static_cast<int>(l.y() / p));
  };
  // Not waiting yet: each is in the other's way, as any hovering drone.
  EXPECT_TRUE(blocked_at(perceive(sc, st, a, 30), b.view.position));
  EXPECT_TRUE(blocked_at(perceive(sc, st, b, 30), a.view.position));
  a.waits = b.waits = 1;
  // Both waiting: the one with less charge left plans through the other, which stays in its way.
  EXPECT_TRUE(goes_before(sc, a, b));
  EXPECT_FALSE(goes_before(sc, b, a));
  EXPECT_FALSE(blocked_at(perceive(sc, st, a, 30), b.view.position));
  EXPECT_TRUE(blocked_at(perceive(sc, st, b, 30), a.view.position));
  // c has even less left but is not waiting: it hovers in a's way, and goes before no one.
  EXPECT_TRUE(blocked_at(perceive(sc, st, a, 30), c.view.position));
  EXPECT_FALSE(goes_before(sc, c, a));
  // Equal charge: the lower id goes first.
  b.view.battery_wh = a.view.battery_wh;
  EXPECT_TRUE(goes_before(sc, a, b));
  EXPECT_FALSE(goes_before(sc, b, a));
  // With another layer to take, nobody goes before anyone.
  const ScenarioDef two = test::scenario(test::open_world(3));
  EXPECT_FALSE(goes_before(two, a, b));
  // A drone cruising is no waiting drone to plan through.
  b.view.phase = Phase::cruise;
  EXPECT_FALSE(goes_before(sc, a, b));
}

}  // namespace
}  // namespace autodrone::sim
