// Every query of the MovingAI maps shipped in scenarios/maps: the any-angle
// length is never longer than the .scen reference (an 8- or 4-connected grid
// optimum), every path is obstacle-free by the reference checker, and the paper
// method agrees with the fast one where it runs in reasonable time. A planner
// after warm_up() gives the same lengths as one filling its cache as it goes.
#include "autodrone/planner/planner.hpp"
#include "autodrone/planner/scen.hpp"
#include "reference.hpp"

#include <gtest/gtest.h>


namespace ap = autodrone::planner;

namespace {

struct Query {
  ap::Vec2 from, to;
  double reference = 0;
};

std::vector<Query> load_scen(const std::string& path, const ap::Grid& g) {
  const std::vector<ap::ScenQuery> scen = ap::load_scen(path);
  ap::check_scen_matches(scen, g, path);
  std::vector<Query> out;
  for (const ap::ScenQuery& q : scen) {
    const auto [from, to] = ap::scen_endpoints(q, g.cell_size());
    out.push_back({from, to, q.optimal});
  }
  return out;
}

class MovingAiMap : public testing::TestWithParam<const char*> {};

TEST_P(MovingAiMap, NeverLongerThanTheGridReference) {
  const std::string base = std::string(AUTODRONE_MAPS_DIR) + "/" + GetParam();
  const ap::Grid grid = ap::Grid::from_movingai(base);
  const auto queries = load_scen(base + ".scen", grid);
  ASSERT_GT(queries.size(), 50u);
  const reference::Map ref = reference::Map::from(grid);
  ap::Planner planner(grid);
  // The same queries after warm_up(), which prunes by dead ends and reach
  // boxes: the same lengths.
  ap::Planner warm(grid);
  warm.warm_up();
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Query& q = queries[i];
    const ap::PlanResult r = planner.plan(q.from, q.to);
    ASSERT_TRUE(r.found()) << "query " << i << ": " << r.reason;
    const ap::PlanResult w = warm.plan(q.from, q.to);
    ASSERT_TRUE(w.found()) << "query " << i << " (warmed up): " << w.reason;
    ASSERT_NEAR(w.length, r.length, 1e-9) << "query " << i << " (warmed up)";
    ASSERT_LE(r.length, q.reference + 1e-4) << "query " << i;
    // Any-angle paths are at least the straight line.
    ASSERT_GE(r.length, (q.to - q.from).norm() - 1e-9);
    for (std::size_t k = 0; k + 1 < r.waypoints.size(); ++k)
      ASSERT_TRUE(reference::segment_free(ref, r.waypoints[k], r.waypoints[k + 1], true)) << "query " << i << " leg " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, MovingAiMap,
                         testing::Values("dao/arena.map", "dao/den520d.map", "mazes/maze_000.map", "rooms/16room_000.map",
                                         "random20/random512-20-0.map", "starcraft/CatwalkAlley.map"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n) if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(MovingAiPaperMethod, AgreesWithFastOnArena) {
  const std::string base = std::string(AUTODRONE_MAPS_DIR) + "/dao/arena.map";
  const ap::Grid grid = ap::Grid::from_movingai(base);
  ap::Planner paper(grid, {ap::Method::paper});
  ap::Planner fast(grid, {ap::Method::fast});
  for (const Query& q : load_scen(base + ".scen", grid)) {
    const ap::PlanResult a = paper.plan(q.from, q.to), b = fast.plan(q.from, q.to);
    ASSERT_TRUE(a.found());
    ASSERT_NEAR(a.length, b.length, 1e-9);
  }
}

}  // namespace
