// scenarios/paper: the shortest S-D path pinned beside each scenario holds for
// both planner methods and, where it can run, for the brute-force reference.
#include "../planner/reference.hpp"
#include "autodrone/planner/planner.hpp"
#include "autodrone/sim/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace ap = autodrone::planner;
namespace sim = autodrone::sim;
namespace fs = std::filesystem;

TEST(PaperScenarios, PinnedShortestPathsHold) {
  int checked = 0, by_reference = 0;
  for (const auto& entry : fs::directory_iterator(AUTODRONE_SCENARIOS_DIR "/paper")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const sim::ScenarioDef sc = sim::load_scenario(entry.path());
    fs::path pinned = entry.path();
    pinned.replace_extension(".expected.json");
    std::ifstream in(pinned);
    ASSERT_TRUE(in) << "no " << pinned;
    const nlohmann::json e = nlohmann::json::parse(in);
    ASSERT_EQ(sc.bases.size(), 1u);
    ASSERT_EQ(sc.orders.size(), 1u);
    const ap::Vec2 s = sc.bases[0].position, d = sc.orders[0].destination;
    EXPECT_DOUBLE_EQ(e["from"][0].get<double>(), s.x());
    EXPECT_DOUBLE_EQ(e["from"][1].get<double>(), s.y());
    EXPECT_DOUBLE_EQ(e["to"][0].get<double>(), d.x());
    EXPECT_DOUBLE_EQ(e["to"][1].get<double>(), d.y());
    const double length = e["length"].get<double>();
    const ap::PlanResult fast = ap::Planner(sc.map, {ap::Method::fast}).plan(s, d);
    const ap::PlanResult paper = ap::Planner(sc.map, {ap::Method::paper}).plan(s, d);
    ASSERT_TRUE(fast.found());
    ASSERT_TRUE(paper.found());
    EXPECT_NEAR(fast.length, length, 1e-6);
    EXPECT_NEAR(paper.length, fast.length, 1e-9);
    EXPECT_EQ(static_cast<int>(fast.waypoints.size()) - 2, e["deflections"].get<int>());
    EXPECT_TRUE(ap::path_is_free(sc.map, fast.waypoints, true));
    if (sc.map.width() * sc.map.height() <= 600) {
      const double p = sc.map.cell_size();
      const reference::Graph g(reference::Map::from(sc.map), true);
      EXPECT_NEAR(g.shortest(s / p, d / p) * p, length, 1e-6);
      ++by_reference;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 5);
  EXPECT_EQ(by_reference, 3);
}
