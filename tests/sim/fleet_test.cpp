// Room: fleet. The one check of an order, the dispatcher's choice and its
// range, a pad's queue, chargers in turn, an accepted order not planned twice.
#include "fleet.hpp"

#include "airspace.hpp"
#include "fixtures.hpp"
#include "flight.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace autodrone::sim {
namespace {

// Two bases at either end of a 200 m x 100 m world; a box at x = 96..104, y = 40..60,
// and a walled-in pocket at x = 150..170, y = 70..90 (walls 2 m thick).
const std::string kTwoBases = test::boxes_world(
    200, 100, {{96, 40, 104, 60}, {150, 70, 170, 72}, {150, 88, 170, 90}, {150, 70, 152, 90}, {168, 70, 170, 90}},
    "  - {name: west, position: [10, 50], drones: 1}\n  - {name: east, position: [190, 50], drones: 1}\n");

OrderDef order_to(Vec2 to, double payload = 0.5, std::string id = "o") {
  OrderDef o;
  o.id = std::move(id);
  o.destination = to;
  o.payload = payload;
  return o;
}

TEST(Fleet, OneCheckOfAnOrderWithItsReason) {
  const ScenarioDef sc = test::scenario(kTwoBases);
  State st(sc);
  EXPECT_FALSE(check_order(sc, st, order_to({50, 20})));
  EXPECT_EQ(*check_order(sc, st, order_to({250, 20})), "destination is outside the map");
  EXPECT_EQ(*check_order(sc, st, order_to({NAN, 20})), "destination is not a finite point");
  EXPECT_EQ(*check_order(sc, st, order_to({100, 50})), "destination is inside an obstacle (taller than any cruise altitude)");
  EXPECT_EQ(*check_order(sc, st, order_to({50, 20}, NAN)), "payload is not a finite number");
  EXPECT_EQ(*check_order(sc, st, order_to({50, 20}, -1)), "payload must be >= 0");
  EXPECT_NE(check_order(sc, st, order_to({50, 20}, 50))->find("exceeds the drones' maximum"), std::string::npos);
  OrderDef late = order_to({50, 20});
  late.deadline = INFINITY;
  EXPECT_EQ(*check_order(sc, st, late), "deadline is not a finite number");
  EXPECT_EQ(*check_order(sc, st, order_to({160, 80})), "unreachable from every base in range");
  ScenarioDef weak = sc;
  weak.drone.battery_wh = 2;
  EXPECT_EQ(*check_order(weak, st, order_to({50, 20})), "beyond every drone's range from its base");
}

TEST(Fleet, ADropPointOnARoofIsValidAtOrAboveTheRoof) {
  // A 40 m building at x = 96..104, y = 40..60; layers at 30 and 60 m.
  const ScenarioDef sc = test::scenario(
      "world: {width: 200, height: 100, cell: 2}\nmap: {polygons: [{box: [96, 40, 104, 60], height: 40}]}\n"
      "bases:\n  - {position: [10, 50], drones: 1}\nperception: {radius: 40, time: 1}\nlayers: [30, 60]\n");
  State st(sc);
  OrderDef o = order_to({100, 50});
  EXPECT_EQ(*check_order(sc, st, o), "destination is inside an obstacle (its roof is at 40 m: a drop point there needs an altitude at or above it)");
  o.altitude = 39.9;
  EXPECT_NE(check_order(sc, st, o)->find("inside an obstacle"), std::string::npos);
  o.altitude = 40;
  EXPECT_FALSE(check_order(sc, st, o)) << *check_order(sc, st, o);
  o.altitude = 60;
  EXPECT_EQ(*check_order(sc, st, o), "destination altitude 60 m is not below the highest cruise altitude, 60 m");
  o.altitude = NAN;
  EXPECT_EQ(*check_order(sc, st, o), "destination altitude must be a finite number >= 0");
  o = order_to({50, 20});
  o.altitude = 12;  // a balcony in the open: in the air, fine
  EXPECT_FALSE(check_order(sc, st, o));
}

TEST(Fleet, NearestDroneWithTheBatteryTakesTheOrder) {
  const ScenarioDef sc = test::scenario(kTwoBases);
  State st(sc);
  st.orders.emplace_back(order_to({150, 30}));
  st.orders.back().released = true;
  dispatch(sc, st);
  EXPECT_EQ(st.drones[1].order, 0);  // east is nearer
  EXPECT_EQ(st.drones[1].view.phase, Phase::takeoff);
  EXPECT_EQ(st.pad_owner[1], 1);
  EXPECT_EQ(st.drones[0].order, -1);

  State low(sc);
  low.drones[1].view.battery_wh = 1;  // east cannot make the round trip
  low.orders.emplace_back(order_to({150, 30}));
  low.orders.back().released = true;
  dispatch(sc, low);
  EXPECT_EQ(low.drones[0].order, 0);
  EXPECT_EQ(low.drones[1].order, -1);
}

TEST(Fleet, ABaseLaunchesOneDroneAtATime) {
  const ScenarioDef sc = test::scenario(kTwoBases);
  ScenarioDef two = sc;
  two.bases[0].drones = 2;
  two.bases[1].drones = 0;
  State st(two);
  for (const char* id : {"a", "b"}) {
    st.orders.emplace_back(order_to({50, 20}, 0.5, id));
    st.orders.back().released = true;
  }
  dispatch(two, st);
  EXPECT_EQ(st.drones[0].order, 0);
  EXPECT_EQ(st.drones[1].order, -1);  // the pad is taken: the second waits
  EXPECT_EQ(st.orders[1].state, OrderState::waiting);
}

TEST(Fleet, ChargersInIdOrder) {
  ScenarioDef sc = test::scenario(kTwoBases);
  sc.bases[0].drones = 3;
  sc.bases[0].chargers = 1;
  State st(sc);
  for (int i = 0; i < 3; ++i) st.drones[static_cast<std::size_t>(i)].view.phase = Phase::charging;
  assign_chargers(sc, st);
  EXPECT_TRUE(st.drones[0].on_charger);
  EXPECT_FALSE(st.drones[1].on_charger);
  EXPECT_FALSE(st.drones[2].on_charger);
  st.drones[0].view.phase = Phase::idle;  // charged: the charger passes on
  assign_chargers(sc, st);
  EXPECT_FALSE(st.drones[0].on_charger);
  EXPECT_TRUE(st.drones[1].on_charger);
}

TEST(Fleet, AnAcceptedOrderIsNotPlannedAgainAtRelease) {
  const ScenarioDef sc = test::scenario(kTwoBases);
  State st(sc);
  Order checked(order_to({50, 20}));
  checked.checked_map = st.map_version;  // as submit() leaves it
  st.orders.push_back(checked);
  Order unchecked(order_to({60, 20}, 0.5, "u"));
  st.orders.push_back(unchecked);
  queue_order(st, 0);
  queue_order(st, 1);
  release_orders(sc, st);
  EXPECT_EQ(st.counters.orders, 2);
  EXPECT_EQ(st.planner_clock.calls_us.size(), 1u);  // only the unchecked one was planned
  // An order checked on an older map is checked again.
  st.orders[0].released = false;
  st.orders[0].checked_map = st.map_version + 1;
  queue_order(st, 0);
  release_orders(sc, st);
  EXPECT_EQ(st.planner_clock.calls_us.size(), 2u);
}

TEST(Fleet, ADroneChangingLayerOverItsPadKeepsItAndTheLaunchesWaiting) {
  // East's drone has taken off and climbs on to its layer right over the pad
  // (its body out of the plane while it does): it still holds the pad, and
  // no drone launches under it. Changing layer 6 m off, it no longer does.
  const std::string yaml = test::boxes_world(200, 100, {}, "  - {name: east, position: [190, 50], drones: 2}\n") + "layers: [30, 60]\n";
  const ScenarioDef sc = test::scenario(yaml);
  State st(sc);
  Drone& d = test::put(sc, st, 0, {190.5, 50}, Phase::perceive, 0);
  d.outbound = true;
  start_vertical(st, d, Phase::change_layer, 60);
  st.pad_owner[0] = 0;
  update_pads(sc, st);
  EXPECT_EQ(st.pad_owner[0], 0);
  st.orders.emplace_back(order_to({100, 50}));
  st.orders.back().released = true;
  dispatch(sc, st);
  EXPECT_EQ(st.drones[1].order, -1);
  EXPECT_EQ(st.drones[1].view.phase, Phase::idle);
  test::put(sc, st, 0, {184, 50}, Phase::perceive, 0);
  start_vertical(st, d, Phase::change_layer, 60);
  update_pads(sc, st);
  EXPECT_EQ(st.pad_owner[0], -1);
}

TEST(Fleet, AnOrderCutOffUntilAScheduledRemovalIsHeldThenResumed) {
  const std::string yaml = test::boxes_world(200, 100, {}, "  - {name: west, position: [10, 50], drones: 1}\n") +
                           "events:\n  - {time: 100, remove_obstacle: {box: [96, 0, 104, 100]}}\n";
  const ScenarioDef sc = test::scenario(yaml);
  State st(sc);
  change_area(sc, st, {{{96, 0}, {104, 0}, {104, 100}, {96, 100}}, 100}, true, "test");
  st.orders.emplace_back(order_to({150, 50}));
  queue_order(st, 0);
  release_orders(sc, st);
  EXPECT_TRUE(st.orders[0].held);
  EXPECT_EQ(st.orders[0].state, OrderState::waiting);
  dispatch(sc, st);
  EXPECT_EQ(st.drones[0].order, -1);  // held: not flown
  recheck_held_orders(sc, st);
  EXPECT_TRUE(st.orders[0].held);  // nothing changed yet
  change_area(sc, st, {{{96, 0}, {104, 0}, {104, 100}, {96, 100}}, 100}, false, "test");
  recheck_held_orders(sc, st);
  EXPECT_FALSE(st.orders[0].held);
  dispatch(sc, st);
  EXPECT_EQ(st.drones[0].order, 0);
  // With no removal scheduled, an order cut off is rejected at once.
  st.next_timed = st.timed_order.size();
  change_area(sc, st, {{{96, 0}, {104, 0}, {104, 100}, {96, 100}}, 100}, true, "test");
  st.orders.emplace_back(order_to({150, 50}, 0.5, "late"));
  queue_order(st, 1);
  release_orders(sc, st);
  EXPECT_EQ(st.orders[1].state, OrderState::rejected);
  EXPECT_EQ(st.orders[1].m.reason, "unreachable from every base in range");
}

// A 90 m x 90 m world of 10 m boxes 10 m apart, from edge to edge: no free
// point lies more than 7.1 m (half a gap's diagonal) from a box.
std::string grid_of_boxes(double clearance, int orders) {
  std::string y = "world: {width: 90, height: 90, cell: 2}\nmap: {polygons: [";
  for (int x = 0; x < 90; x += 20)
    for (int z = 0; z < 90; z += 20)
      y += "{box: [" + std::to_string(x) + ", " + std::to_string(z) + ", " + std::to_string(x + 10) + ", " + std::to_string(z + 10) + "], height: 100}, ";
  return y + "]}\nbases:\n  - {position: [15, 15], drones: 1}\nperception: {radius: 40, time: 1}\nclearance: " + std::to_string(clearance) +
         "\norder_stream: {count: " + std::to_string(orders) + "}\n";
}

TEST(Fleet, AnOrderStreamOnAMapWithNoRoomForItIsRefusedNamingTheField) {
  // 8 m of clearance: no destination can be drawn. Refused after the tenth
  // miss, not after 5 000 destinations of 1 000 random points each.
  const ScenarioDef sc = test::scenario(grid_of_boxes(8, 5000));
  try {
    State st(sc);
    FAIL() << "an order stream with no room for its destinations was accepted";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("inline.yaml: order_stream: 10 of the first 10 destinations found no point", 0), 0u) << what;
    EXPECT_NE(what.find("no room for generated orders"), std::string::npos) << what;
  }
  // With no clearance there is room, and every destination is free ground
  // clear of the boxes.
  const ScenarioDef roomy = test::scenario(grid_of_boxes(0, 200));
  const State st(roomy);
  ASSERT_EQ(st.orders.size(), 200u);
  for (const Order& o : st.orders) {
    EXPECT_TRUE(ground_free(st, o.def.destination));
    EXPECT_TRUE(clear_of_obstacles(st, o.def.destination, roomy.drone.radius));
  }
}

}  // namespace
}  // namespace autodrone::sim
