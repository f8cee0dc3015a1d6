// The world's behaviour on tiny inline scenarios.
#include "autodrone/sim/world.hpp"

#include "autodrone/planner/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace sim = autodrone::sim;
namespace ap = autodrone::planner;

namespace {

sim::ScenarioDef scenario(const std::string& yaml) { return sim::parse_scenario(yaml, "inline.yaml", AUTODRONE_MAPS_DIR); }

// Runs to the end; returns the event log.
std::string run(sim::World& w, int max_steps = 2000000) {
  std::string log;
  for (int i = 0; i < max_steps && !w.finished(); ++i) {
    w.step();
    for (const sim::Event& e : w.step_events()) log += sim::to_json_line(e) + "\n";
  }
  return log;
}

sim::OrderDef order(const std::string& id, sim::Vec2 to, double payload = 0.5) {
  sim::OrderDef o;
  o.id = id;
  o.destination = to;
  o.payload = payload;
  return o;
}

std::size_t count(const std::string& log, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = log.find(what); p != std::string::npos; p = log.find(what, p + 1)) ++n;
  return n;
}

const char* kCity = R"(
seed: 3
world: {width: 300, height: 200, cell: 2}
map:
  polygons:
    - {box: [60, 40, 120, 100], height: 45}
    - {box: [150, 20, 190, 150], height: 25}
    - {box: [210, 100, 280, 130], height: 80}
bases:
  - {position: [10, 10], drones: 2}
  - {position: [290, 190], drones: 1}
perception: {radius: 50, time: 1}
layers: [30, 60]
order_stream: {count: 8, rate_per_hour: 200, payload: [0.2, 1.2]}
moving_obstacles:
  - {size: [4, 12], height: 90, route: [[200, 60], [200, 170]], speed: 1.5}
)";

// A 200 m x 100 m world split by a 100 m wall at x = 96..104 with one 12 m gap (y = 44..56).
const char* kWallWithGap = R"(
world: {width: 200, height: 100, cell: 2}
map:
  polygons:
    - {box: [96, 0, 104, 44], height: 100}
    - {box: [96, 56, 104, 100], height: 100}
)";

// One drone at (20, 50), one order to (100, 50) on an open 200 m x 100 m map, and the given crane (YAML).
std::string crane_over_destination(const std::string& crane) {
  return "world: {width: 200, height: 100, cell: 2}\nmap: {polygons: []}\nbases:\n  - {position: [20, 50], drones: 1}\n"
         "perception: {radius: 60, time: 1}\nlayers: [30]\nmoving_obstacles:\n  - " + crane + "\norders:\n  - {id: a, to: [100, 50]}\n";
}

// 24 drones from four corner bases of a 160 m square, on a single layer, and `orders` orders everywhere.
std::string dense_one_layer(int orders) {
  return R"(
seed: 5
world: {width: 160, height: 160, cell: 2}
map: {polygons: []}
bases:
  - {position: [20, 20], drones: 6}
  - {position: [140, 140], drones: 6}
  - {position: [20, 140], drones: 6}
  - {position: [140, 20], drones: 6}
perception: {radius: 60, time: 1}
layers: [30]
order_stream: {count: )" + std::to_string(orders) + ", rate_per_hour: 6000, payload: [0.2, 1.0]}\n";
}

}  // namespace

TEST(World, SameScenarioSameEventLog) {
  const sim::ScenarioDef def = scenario(kCity);
  sim::World a(def), b(def);
  const std::string la = run(a), lb = run(b);
  EXPECT_GT(count(la, "\"delivered\""), 0u);
  EXPECT_EQ(la, lb);
  EXPECT_EQ(a.state_hash(), b.state_hash());
  sim::ScenarioDef other = def;
  other.seed = 4;  // another order stream
  sim::World c(other);
  EXPECT_NE(run(c), la);
}

TEST(World, DeliversEveryOrderWithoutCollisions) {
  sim::World w(scenario(kCity));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.orders, 8);
  EXPECT_EQ(m.delivered, 8) << log;
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.failures, 0);
  EXPECT_EQ(count(log, "\"returned\""), 8u);
  double round_trips_wh = 0;
  for (const sim::OrderMetrics& o : m.per_order) {
    EXPECT_GE(o.greedy_ratio, 0.999) << o.id;
    EXPECT_GT(o.energy_wh, 0) << o.id;
    round_trips_wh += o.energy_wh;
  }
  // Every drone flew only for orders: the fleet's draw is the sum of the round trips.
  EXPECT_NEAR(m.energy_wh, round_trips_wh, 1e-6 * round_trips_wh);
  // Every journey out and back is recorded.
  ASSERT_EQ(m.journeys.size(), 16u);
  int back = 0;
  for (const sim::JourneyMetrics& j : m.journeys) {
    back += !j.outbound;
    EXPECT_GE(j.greedy_ratio, 0.999);
    EXPECT_GT(j.optimum_m, 0);
  }
  EXPECT_EQ(back, 8);
  for (const sim::DroneView& d : w.drones()) EXPECT_TRUE(d.phase == sim::Phase::idle || d.phase == sim::Phase::charging);
}

TEST(World, NeverPlansBeyondWhatItPerceived) {
  // Each new leg stays inside the perception disc of where it was planned and
  // is obstacle-free in the true static world at the drone's altitude.
  const sim::ScenarioDef def = scenario(kCity);
  sim::World w(def);
  int legs = 0;
  for (int i = 0; i < 2000000 && !w.finished(); ++i) {
    w.step();
    for (const sim::Event& e : w.step_events()) {
      if (e.type != sim::EventType::replanned || e.detail == "waiting for a moving obstacle") continue;
      const sim::DroneView& d = w.drones()[static_cast<std::size_t>(e.drone)];
      const sim::DronePlan plan = w.plan(e.drone);
      ASSERT_GE(plan.leg.size(), 2u);
      for (const sim::Vec2& p : plan.leg) ASSERT_LE((p - d.position).norm(), def.perception_radius + 1e-6);
      std::string why;
      ASSERT_TRUE(ap::path_is_free(def.map.at_altitude(plan.altitude), plan.leg, true, &why)) << why;
      ++legs;
    }
  }
  EXPECT_GT(legs, 20);
}

TEST(World, GreedyJourneysCrossAMazeAndRooms) {
  // Windows much smaller than the map force long journeys over many stops.
  for (const char* map : {"mazes/maze_000.map", "rooms/16room_000.map"}) {
    const ap::Grid grid = ap::Grid::from_movingai(std::string(AUTODRONE_MAPS_DIR) + "/" + map);
    auto free_near = [&](int x0, int y0) {
      for (int r = 0; r < 40; ++r)
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx)
            if (grid.inside(x0 + dx, y0 + dy) && !grid.blocked(x0 + dx, y0 + dy))
              return std::to_string(x0 + dx) + ".5, " + std::to_string(y0 + dy) + ".5";
      return std::string("0, 0");
    };
    const std::string yaml = std::string("world: {cell: 1}\nmap: {movingai: ") + map + "}\nbases:\n  - {position: [" + free_near(2, 250) +
                             "]}\ndrone: {battery_wh: 5000, radius: 0.1}\nclearance: 0.1\nperception: {radius: 40, time: 1}\n"
                             "orders:\n  - {id: far, to: [" + free_near(90, 160) + "]}\n";
    sim::World w(scenario(yaml));
    const std::string log = run(w);
    const sim::Metrics m = w.metrics();
    ASSERT_EQ(m.delivered, 1) << map << "\n" << log.substr(log.size() > 3000 ? log.size() - 3000 : 0);
    EXPECT_GT(m.per_order[0].stops, 2) << map;
    EXPECT_EQ(m.collisions, 0) << map;
  }
}

TEST(World, MovingObstacleAcrossTheCorridorIsNeverHit) {
  // A wall with one gap; an obstacle slides back and forth across the gap's
  // exit, 3 m from the wall, at a fifth of cruise speed (2.4 m/s, the most a
  // scenario allows). The in-flight checks follow its published route, turns
  // included (with its velocity alone they missed the turns, and drones were
  // hit above 2.2 m/s).
  sim::World w(scenario(std::string(kWallWithGap) + R"(
bases:
  - {position: [10, 50], drones: 3}
perception: {radius: 60, time: 1}
moving_obstacles:
  - {size: [6, 6], height: 100, route: [[110, 40], [110, 60]], speed: 2.4}
orders:
  - {id: a, to: [190, 50]}
  - {id: b, to: [190, 20], release: 30}
  - {id: c, to: [190, 80], release: 60}
)"));
  run(w);
  EXPECT_EQ(w.metrics().delivered, 3);
  EXPECT_EQ(w.metrics().collisions, 0);
}

TEST(World, BadOrdersGetReasonsAndTheDispatcherKeepsItsRange) {
  sim::World w(scenario(R"(
world: {width: 4000, height: 200, cell: 4}
map:
  polygons:
    - {box: [100, 100, 140, 140], height: 100}
bases:
  - {position: [10, 10], drones: 2}
drone: {battery_wh: 60, max_payload: 2}
orders:
  - {id: near, to: [300, 50]}
)"));
  EXPECT_EQ(w.submit(order("inside", {120, 120})).reason, "destination is inside an obstacle (taller than any cruise altitude)");
  EXPECT_EQ(w.submit(order("outside", {-5, 10})).reason, "destination is outside the map");
  EXPECT_NE(w.submit(order("heavy", {300, 20}, 5.0)).reason.find("exceeds the drones' maximum"), std::string::npos);
  EXPECT_EQ(w.submit(order("far", {3990, 100})).reason, "beyond every drone's range from its base");
  EXPECT_EQ(w.submit(order("near", {200, 20})).reason, "duplicate order id 'near'");
  EXPECT_TRUE(w.submit(order("ok", {400, 150})).accepted);
  run(w);
  EXPECT_EQ(w.metrics().delivered, 2);
  EXPECT_EQ(w.metrics().failures, 0);  // never sent out beyond its battery
}

TEST(World, TimedEventsChangeTheWorld) {
  sim::World w(scenario(R"(
world: {width: 200, height: 100, cell: 2}
map: {polygons: []}
bases:
  - {position: [10, 50], drones: 2}
orders:
  - {id: a, to: [190, 50]}
events:
  - {time: 5, add_obstacle: {box: [90, 0, 110, 90], height: 100}}
  - {time: 6, fail_drone: 1}
)"));
  const std::string log = run(w);
  EXPECT_EQ(count(log, "obstacle_added"), 1u);
  EXPECT_EQ(count(log, "\"failure\",\"drone\":1"), 1u);
  EXPECT_EQ(w.metrics().delivered, 1);
  EXPECT_EQ(w.metrics().collisions, 0);
}

TEST(World, PapersLayerHeuristicPicksTheLayerWithFewestObstacles) {
  // Low buildings everywhere on the way: the higher layer sees none of them.
  sim::World w(scenario(R"(
world: {width: 200, height: 100, cell: 2}
map:
  polygons:
    - {box: [40, 20, 60, 80], height: 40}
    - {box: [100, 20, 120, 80], height: 40}
bases:
  - {position: [10, 50], drones: 1}
layers: [30, 60]
orders:
  - {id: a, to: [190, 50]}
)"));
  const std::string log = run(w);
  EXPECT_NE(log.find("\"altitude_changed\",\"drone\":0"), std::string::npos);
  EXPECT_NE(log.find("30.0 m -> 60.0 m"), std::string::npos);
  const sim::Metrics m = w.metrics();
  ASSERT_EQ(m.delivered, 1);
  EXPECT_NEAR(m.per_order[0].distance_m, 180.0, 0.5);  // straight over the low roofs
}

TEST(World, ChargersAreSharedInTurn) {
  // Two drones, one charger: the second charges only once the first is full.
  sim::World w(scenario(R"(
world: {width: 200, height: 100, cell: 2}
map: {polygons: []}
bases:
  - {position: [10, 50], drones: 2, chargers: 1}
drone: {battery_wh: 60, charge_w: 600}
orders:
  - {id: a, to: [150, 50]}
  - {id: b, to: [150, 20], release: 1}
)"));
  std::vector<std::pair<double, int>> charged;
  while (w.time() < 3000) {  // past "finished": charging goes on at home
    w.step();
    for (const sim::Event& e : w.step_events())
      if (e.type == sim::EventType::charged) charged.emplace_back(e.time, e.drone);
  }
  ASSERT_EQ(charged.size(), 2u);
  // Each top-up takes about the same time; one charger means they do not overlap.
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.delivered, 2);
  double used[2] = {0, 0};
  for (const sim::OrderMetrics& o : m.per_order) used[o.id == "a" ? 0 : 1] = o.energy_wh;
  const double top_up_s = std::min(used[0], used[1]) * 3600 / 600;
  EXPECT_GE(charged[1].first - charged[0].first, top_up_s - 1.0);
}

TEST(World, ReplansAreCountedByReason) {
  sim::World w(scenario(kCity));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  ASSERT_TRUE(m.replans_by_reason.count("to goal"));
  int total = 0;
  for (const auto& [reason, n] : m.replans_by_reason) total += n;
  EXPECT_EQ(static_cast<std::size_t>(total), count(log, "\"replanned\""));
  EXPECT_EQ(m.replans_by_reason.at("to goal"), static_cast<int>(count(log, "\"detail\":\"to goal\"")));
}

TEST(World, EveryPhaseChangeIsAnEvent) {
  sim::World w(scenario("world: {width: 200, height: 100, cell: 2}\nmap: {polygons: []}\nbases:\n  - {position: [10, 50]}\n"
                        "orders:\n  - {id: a, to: [150, 50]}\n"));
  const std::string log = run(w);
  for (const char* change : {"idle -> takeoff", "takeoff -> perceive", "perceive -> cruise", "cruise -> descend", "descend -> deliver",
                             "deliver -> climb", "climb -> perceive", "cruise -> land", "land -> charging"})
    EXPECT_NE(log.find(change), std::string::npos) << change;
}

TEST(World, ShortestLayerAlternativeClimbsWhenTheLowLayerIsClosed) {
  // A wall closing the low layer from edge to edge: once it is in view the
  // low layer has no way through, and "shortest" climbs over it.
  const std::string yaml = R"(
world: {width: 200, height: 100, cell: 2}
map:
  polygons:
    - {box: [96, 0, 104, 100], height: 45}
bases:
  - {position: [10, 50]}
layers: [30, 60]
layer_choice: shortest
orders:
  - {id: a, to: [190, 50]}
)";
  sim::World w(scenario(yaml));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  ASSERT_EQ(m.delivered, 1);
  EXPECT_NE(log.find("30.0 m -> 60.0 m"), std::string::npos);
  EXPECT_NEAR(m.per_order[0].distance_m, 180.0, 0.5);  // straight over the wall
}

TEST(World, DenseTrafficOnOneLayerKeepsSeparation) {
  // 24 drones from four corner bases on a single layer, orders everywhere: the
  // ways cross all the time. Drones give way by a fixed right of way, wait for
  // one another where the way is taken, and none is given up for it.
  sim::World w(scenario(dense_one_layer(150)));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.delivered, 150);
  EXPECT_EQ(m.failures, 0);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.separation_losses, 0);
}

TEST(World, AJamAtAGapClearsOneWaitingDroneAtATime) {
  // One layer, a wall with a 10 m gap, 20 drones west of it and 60 orders
  // east of it at once: drones going out and coming home meet at the gap and
  // hover, each in the others' way. The waiting drone with the least charge
  // plans through the waiting drones that come after it, and they step
  // aside. (Without that rule two drones ran their batteries too low waiting
  // and gave their orders up: 58 of 60 delivered.)
  std::string orders = "orders:\n";
  for (int i = 0; i < 60; ++i)
    orders += "  - {id: r" + std::to_string(i) + ", to: [" + std::to_string(130 + (i % 6) * 10) + ", " + std::to_string(15 + (i % 7) * 11) + "]}\n";
  sim::World w(scenario(R"(
seed: 3
world: {width: 200, height: 100, cell: 2}
map:
  polygons:
    - {box: [96, 0, 104, 44], height: 100}
    - {box: [96, 54, 104, 100], height: 100}
bases:
  - {position: [20, 50], drones: 20}
drone: {battery_wh: 60}
perception: {radius: 60, time: 1}
layers: [30]
)" + orders));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.delivered, 60);
  EXPECT_EQ(m.rejected, 0);
  EXPECT_EQ(m.failures, 0);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.separation_losses, 0);
  EXPECT_GE(count(log, "evading a moving obstacle\""), 1u);  // the ones that yield step aside
}

TEST(World, TurnsBackWhenTheDestinationTurnsOutUnreachable) {
  // After takeoff a tall ring closes round the destination.
  sim::World w(scenario(R"(
world: {width: 300, height: 100, cell: 2}
map: {polygons: []}
bases:
  - {position: [10, 50]}
perception: {radius: 40, time: 2}
orders:
  - {id: walled, to: [260, 50]}
events:
  - {time: 1, add_obstacle: {box: [240, 30, 244, 70], height: 100}}
  - {time: 1, add_obstacle: {box: [276, 30, 280, 70], height: 100}}
  - {time: 1, add_obstacle: {box: [240, 30, 280, 34], height: 100}}
  - {time: 1, add_obstacle: {box: [240, 66, 280, 70], height: 100}}
)"));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.failures, 0);
  ASSERT_EQ(m.rejected, 1);
  EXPECT_EQ(m.per_order[0].reason, "aborted: destination unreachable as perceived");
  EXPECT_EQ(count(log, "\"returned\""), 1u);
}

TEST(World, TurnsBackBeforeTheBatteryRunsOut) {
  // After takeoff a wall appears that only a long detour passes, round its far
  // end: the battery covers the estimate of the straight way, not the detour.
  // The memory takes the unseen end of the wall near the base as free, so a
  // way home through it looks short; the drone must not trust it.
  for (int battery : {60, 70, 80}) {
    sim::World w(scenario(R"(
world: {width: 400, height: 1200, cell: 4}
map: {polygons: []}
bases:
  - {position: [20, 100]}
drone: {battery_wh: )" + std::to_string(battery) + R"(}
perception: {radius: 80, time: 2}
orders:
  - {id: far, to: [380, 100]}
events:
  - {time: 1, add_obstacle: {box: [196, 0, 204, 1150], height: 100}}
)"));
    const std::string log = run(w);
    const sim::Metrics m = w.metrics();
    const std::string tail = log.substr(log.size() > 1500 ? log.size() - 1500 : 0);
    EXPECT_EQ(m.failures, 0) << battery << " Wh\n" << tail;
    ASSERT_EQ(m.rejected, 1) << battery << " Wh\n" << tail;
    EXPECT_EQ(m.per_order[0].reason, "aborted: battery low: returning to base");
    EXPECT_EQ(count(log, "\"returned\""), 1u);
    for (const sim::DroneView& d : w.drones()) EXPECT_GT(d.battery_wh, 0.0) << battery << " Wh";
  }
}

TEST(World, TakesAnotherLayerWhenMoversBlockItsOwn) {
  // A wall as tall as every layer with one gap; a 45 m crane stands in the
  // gap. On the low layer only the crane is in the way, and it does not move
  // on: the drone climbs to the layer above it instead of waiting there for
  // ever (homebound) or giving the order up (outbound).
  sim::World w(scenario(std::string(kWallWithGap) + R"(
bases:
  - {position: [10, 50], drones: 1}
perception: {radius: 60, time: 1}
layers: [30, 60]
moving_obstacles:
  - {size: [8, 12], height: 45, route: [[100, 50], [100, 50]], speed: 0}
orders:
  - {id: a, to: [190, 50]}
)"));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.delivered, 1);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GE(count(log, "changing layer: movers block the way on this one"), 1u);
  // It waits a few looks first (the crane might move on), not the 30 after
  // which it would look for a way round, which does not exist.
  EXPECT_LT(count(log, "waiting for a moving obstacle\""), 10u) << log;
}

TEST(World, ClimbsBackBesideAShuttlingCrane) {
  // The destination is 10 m from the line a crane shuttles along, 8 m from its
  // side: the crane never comes within the clearance of the drone's column,
  // so the drone descends, delivers, climbs back and flies home.
  sim::World w(scenario(R"(
world: {width: 200, height: 100, cell: 2}
map: {polygons: []}
bases:
  - {position: [20, 50], drones: 1}
perception: {radius: 60, time: 1}
layers: [30]
end_time: 1500
moving_obstacles:
  - {size: [4, 16], height: 100, route: [[100, 35], [100, 65]], speed: 1.5}
orders:
  - {id: a, to: [110, 50]}
)"));
  run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.delivered, 1);
  EXPECT_EQ(m.failures, 0);
  EXPECT_EQ(m.collisions, 0);
  const sim::Phase home = w.drones()[0].phase;
  EXPECT_TRUE(home == sim::Phase::charging || home == sim::Phase::idle) << sim::to_string(home);
}

TEST(World, GivesUpADestinationNoGapEverOpensOver) {
  // Cranes' routes are published. One shuttles over the first destination
  // (never 27 s away, the time to go down, drop and climb back); another
  // stands over the second. The drone sees that no gap will open, gives each
  // order up with that reason and flies home, instead of hovering its battery
  // down.
  for (const char* crane : {"{size: [4, 16], height: 100, route: [[100, 20], [100, 80]], speed: 1.5}",
                            "{size: [20, 20], height: 100, route: [[100, 45], [100, 55]], speed: 1}"}) {
    sim::World w(scenario(crane_over_destination(crane)));
    const std::string log = run(w);
    const sim::Metrics m = w.metrics();
    EXPECT_EQ(m.delivered, 0) << crane;
    EXPECT_EQ(m.rejected, 1) << crane;
    EXPECT_EQ(m.failures, 0) << crane;
    EXPECT_EQ(m.collisions, 0) << crane;
    EXPECT_EQ(count(log, "aborted: the way down to the destination is never clear of moving obstacles"), 1u) << log;
    EXPECT_LT(w.time(), 300.0) << crane;  // no long hover first
  }
}

TEST(World, MaxFailuresCountsOnlyDronesThatFailedOnTheirOwn) {
  // A timed event fails a drone: the scenario asked for it, so max_failures
  // does not count it; a drone that fails on its own does count.
  sim::World w(scenario(std::string(kCity) + "events:\n  - {time: 20, fail_drone: 0}\nexpect: {max_failures: 0}\n"));
  run(w);
  sim::Metrics m = w.metrics();
  EXPECT_EQ(m.failures, 1);
  EXPECT_EQ(m.injected_failures, 1);
  EXPECT_TRUE(sim::check_expectations(w.scenario().expect, m).empty());
  ++m.failures;  // as if one had also run out of battery
  const std::vector<std::string> failed = sim::check_expectations(w.scenario().expect, m);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0], "max_failures: 1 drones failed on their own");
}

TEST(World, WithoutAvoidanceTheCountersFire) {
  // The dense world above with `traffic: none`: drones fly their plans blind,
  // and the accounting, which does not depend on the avoidance, sees them meet.
  sim::World w(scenario(dense_one_layer(60) + "traffic: none\n"));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_GT(m.collisions, 0);
  EXPECT_GT(m.separation_losses, 0);
  EXPECT_NE(log.find("\"type\":\"collision\""), std::string::npos);
  EXPECT_NE(log.find("\"type\":\"separation_lost\""), std::string::npos);
}

TEST(World, ADescentIntoAMoversPathIsCountedIn3D) {
  // A crane sweeps across the destination's column while the drone goes down:
  // with avoidance the drone waits for a gap; without, the 3D check counts the
  // loss of separation and the collision that Box2D, out of the plane, cannot see.
  const std::string world = crane_over_destination("{name: crane, size: [4, 4], height: 50, route: [[100, 2], [100, 98]], speed: 1.2}");
  for (const char* traffic : {"avoid", "none"}) {
    sim::World w(scenario(world + "traffic: " + traffic + "\n"));
    const std::string log = run(w);
    const sim::Metrics m = w.metrics();
    EXPECT_EQ(m.delivered, 1) << traffic;
    if (std::string(traffic) == "avoid") {
      EXPECT_EQ(m.collisions, 0);
      EXPECT_EQ(m.separation_losses, 0);
    } else {
      EXPECT_GT(m.separation_losses, 0);
      EXPECT_NE(log.find("with moving obstacle crane (3D)"), std::string::npos) << log;
    }
  }
}

TEST(World, VerticalFlightTakesItsTimeAndEnergy) {
  // Takeoff to 30 m at 3 m/s with 3 m/s^2: 30 / 3 + 3 / 3 = 11 s; z rises
  // smoothly, vz never beyond the climb rate, and the climb costs more than hovering.
  sim::World w(scenario(std::string(kWallWithGap) + R"(
bases:
  - {position: [10, 50], drones: 1}
drone: {climb_rate: 3, descent_rate: 2, acceleration: 3}
layers: [30]
orders:
  - {id: a, to: [60, 50]}
)"));
  double last_z = 0, takeoff_end = -1, max_vz = 0;
  const double dt = 1.0 / w.scenario().step_hz;
  while (!w.finished() && w.time() < 600) {
    w.step();
    const sim::DroneView& d = w.drones()[0];
    EXPECT_LE(std::abs(d.altitude - last_z), 3.0 * dt + 1e-9) << "z jumped at t = " << w.time();
    max_vz = std::max(max_vz, d.vertical_speed);
    if (d.phase == sim::Phase::perceive && takeoff_end < 0) takeoff_end = w.time();
    last_z = d.altitude;
  }
  EXPECT_NEAR(takeoff_end, 11.0, 0.25);
  EXPECT_LE(max_vz, 3.0 + 1e-9);
  EXPECT_GT(max_vz, 2.9);
  EXPECT_EQ(w.metrics().delivered, 1);
}

TEST(World, OrdersBehindAClosureAreDeliveredOnceItIsGone) {
  // A wall closes the way east at t = 1 and is removed at t = 1800 (a closure
  // with a published end). The first order is flown, found unreachable as
  // perceived and goes back to the book, held; the second is held at its
  // release. Once the wall is gone both are delivered, the drone's memory of
  // the wall (seen long ago) tried again rather than trusted.
  sim::World w(scenario(R"(
world: {width: 400, height: 100, cell: 4}
map: {polygons: []}
bases:
  - {position: [20, 50], drones: 1}
drone: {battery_wh: 400}
perception: {radius: 60, time: 2}
memory: {share: drone, forget_after: 600}
orders:
  - {id: first, to: [380, 50]}
  - {id: later, to: [370, 30], release: 600}
events:
  - {time: 1, add_obstacle: {box: [196, 0, 204, 100], height: 100}}
  - {time: 1800, remove_obstacle: {box: [196, 0, 204, 100]}}
)"));
  const std::string log = run(w);
  const sim::Metrics m = w.metrics();
  EXPECT_EQ(m.delivered, 2) << log.substr(log.size() > 3000 ? log.size() - 3000 : 0);
  EXPECT_EQ(m.rejected, 0);
  EXPECT_EQ(m.failures, 0);
  EXPECT_EQ(count(log, "\"order_held\""), 2u);
  EXPECT_EQ(count(log, "\"order_resumed\""), 2u);
  EXPECT_TRUE(log.find("\"type\":\"delivered\"") > log.find("\"obstacle_removed\""));
}

namespace {

// A 40 m building with a pad on its roof at (200, 50, 40), 190 m from the base; a 20 m block on the way.
const char* kRoofWorld = R"(
world: {width: 300, height: 100, cell: 2}
map:
  polygons:
    - {box: [190, 40, 210, 60], height: 40}
    - {box: [100, 0, 110, 70], height: 20}
bases:
  - {position: [10, 50], drones: 1}
drone: {cruise_speed: 12, acceleration: 3, climb_rate: 3, descent_rate: 2}
perception: {radius: 80, time: 1}
layers: [30, 60]
clearance: 1
orders:
  - {id: roof, to: [200, 50, 40]}
)";

// What a run to a roof shows of the drone's altitude.
struct RoofRun {
  std::string log;
  double deliver_z = -1;                  // altitude while delivering
  double cruise_z_min = 1e9, cruise_z_max = -1e9;
  double cruise_vz_min = 0, cruise_vz_max = 0;
  double worst_gap = 1e9;                 // least altitude above the obstacle under the drone, in cruise
  double final_z = -1;
  bool plan_z_matches = true;             // in cruise, the published plan's leg_z is the leg's (empty on layers)
  int plane_legs_seen = 0;
};

RoofRun fly_to_the_roof(const std::string& extra) {
  sim::World w(scenario(std::string(kRoofWorld) + extra));
  RoofRun r;
  const ap::Grid& map = w.map();
  for (int i = 0; i < 400000 && !w.finished(); ++i) {
    w.step();
    for (const sim::Event& e : w.step_events()) r.log += sim::to_json_line(e) + "\n";
    const sim::DroneView& d = w.drones()[0];
    if (d.phase == sim::Phase::deliver) r.deliver_z = d.altitude;
    if (d.phase == sim::Phase::cruise) {
      r.cruise_z_min = std::min(r.cruise_z_min, d.altitude);
      r.cruise_z_max = std::max(r.cruise_z_max, d.altitude);
      r.cruise_vz_min = std::min(r.cruise_vz_min, d.vertical_speed);
      r.cruise_vz_max = std::max(r.cruise_vz_max, d.vertical_speed);
      const int cx = static_cast<int>(d.position.x() / map.cell_size()), cy = static_cast<int>(d.position.y() / map.cell_size());
      r.worst_gap = std::min(r.worst_gap, d.altitude - (map.blocked(cx, cy) ? map.obstacle_height(cx, cy) : 0.0));
      const sim::DronePlan p = w.plan(0);
      if (!p.leg_z.empty()) {
        ++r.plane_legs_seen;
        if (p.leg_z.size() != p.leg.size() || std::abs(p.altitude - d.altitude) > 1e-9) r.plan_z_matches = false;
      }
    }
  }
  r.final_z = w.drones()[0].altitude;
  EXPECT_TRUE(w.finished());
  EXPECT_EQ(w.counters().collisions, 0);
  EXPECT_EQ(w.counters().separation_losses, 0);
  return r;
}

}  // namespace

TEST(World, OnLayersADropPointOnARoofIsComeDownToFromALayerAboveIt) {
  const RoofRun r = fly_to_the_roof("layer_choice: fewest_cells\n");
  EXPECT_EQ(count(r.log, "\"type\":\"delivered\""), 1u) << r.log;
  EXPECT_DOUBLE_EQ(r.deliver_z, 40);  // on the roof, not on the ground
  EXPECT_EQ(count(r.log, "30.0 m -> 60.0 m"), 1u);  // the roof is above the 30 m layer
  EXPECT_DOUBLE_EQ(r.final_z, 0);     // landed at its base
  EXPECT_EQ(r.cruise_vz_min, 0);      // level legs
  EXPECT_EQ(r.cruise_vz_max, 0);
  EXPECT_EQ(r.plane_legs_seen, 0);
}

TEST(World, OnPlanesTheAltitudeChangesAlongTheLegWithinTheClimbRate) {
  const RoofRun r = fly_to_the_roof("layer_choice: planes\n");
  EXPECT_EQ(count(r.log, "\"type\":\"delivered\""), 1u) << r.log;
  EXPECT_DOUBLE_EQ(r.deliver_z, 40);
  EXPECT_EQ(count(r.log, "altitude_changed"), 0u) << r.log;  // no change of layer at a stop: every leg on a plane
  EXPECT_EQ(count(r.log, "no plane holds"), 0u) << r.log;
  // Up from the 30 m floor to the roof's approach (40 m + radius + clearance + 1 m) along the legs.
  EXPECT_NEAR(r.cruise_z_min, 30, 1e-6);
  EXPECT_NEAR(r.cruise_z_max, 40 + 0.5 + 1 + 1, 1e-6);
  EXPECT_GT(r.cruise_vz_max, 0.1);
  EXPECT_LE(r.cruise_vz_max, 3 + 1e-6);   // the climb rate
  EXPECT_GE(r.cruise_vz_min, -2 - 1e-6);  // the descent rate
  EXPECT_LT(r.cruise_vz_min, -0.1);       // and down again on the way home
  EXPECT_GE(r.worst_gap, 1.5 - 1e-6);     // never below an obstacle's top plus radius and clearance
  EXPECT_DOUBLE_EQ(r.final_z, 0);
  EXPECT_GT(r.plane_legs_seen, 0);        // the plan says where the leg climbs
  EXPECT_TRUE(r.plan_z_matches);
}
