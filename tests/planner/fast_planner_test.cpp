#include "autodrone/planner/planner.hpp"
#include "reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ap = autodrone::planner;

TEST(FastPlanner, NodesAreConvexCornersOnly) {
  // A 2x2 block has 4 convex corners; the edge midpoints and its centre are not nodes.
  const ap::Grid grid = ap::Grid::parse_ascii("....\n.##.\n.##.\n....\n", "block");
  ap::Planner planner(grid);
  const ap::PlanResult r = planner.plan({0, 0}, {4, 4});
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.vertices, 4u + 2u);
  EXPECT_NEAR(r.length, 2 * std::sqrt(1.0 + 9.0), 1e-12);  // (0,0) -> (1,3) -> (4,4)
}

TEST(FastPlanner, CachedEdgesGiveTheSameAnswersAsAFreshSearch) {
  // A corner expanded a second time gets its tangent edges cached; a planner
  // that has answered many queries must answer like a fresh one (cones only).
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (int m = 0; m < 40; ++m) {
    const int w = 8 + int(30 * unit(rng)), h = 8 + int(30 * unit(rng));
    const ap::Grid grid = reference::random_grid(rng, w, h, 0.3);
    for (bool squeeze : {true, false}) {
      ap::Planner reused(grid, {ap::Method::fast, squeeze});
      for (int q = 0; q < 40; ++q) {
        const ap::Vec2 a(unit(rng) * w, unit(rng) * h), b(std::floor(unit(rng) * (w + 1)), std::floor(unit(rng) * (h + 1)));
        ap::Planner fresh(grid, {ap::Method::fast, squeeze});
        const ap::PlanResult want = fresh.plan(a, b), got = reused.plan(a, b);
        ASSERT_EQ(got.status, want.status);
        if (!want.found()) continue;
        ASSERT_NEAR(got.length, want.length, 1e-9) << "map " << m << " query " << q;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(FastPlanner, AWarmUpOnSeveralThreadsGivesTheSameAnswers) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int m = 0; m < 6; ++m) {
    const int w = 60 + 20 * m, h = 50 + 10 * m;
    const ap::Grid grid = reference::random_grid(rng, w, h, 0.1 + 0.05 * m);
    for (bool squeeze : {true, false}) {
      ap::Planner one(grid, {ap::Method::fast, squeeze}), three(grid, {ap::Method::fast, squeeze});
      one.warm_up(1);
      three.warm_up(3);
      for (int q = 0; q < 60; ++q) {
        const ap::Vec2 a(unit(rng) * w, unit(rng) * h), b(std::floor(unit(rng) * (w + 1)), std::floor(unit(rng) * (h + 1)));
        const ap::PlanResult x = one.plan(a, b), y = three.plan(a, b);
        ASSERT_EQ(x.status, y.status);
        EXPECT_EQ(x.length, y.length) << "map " << m << " query " << q;
        EXPECT_EQ(x.waypoints, y.waypoints);
        EXPECT_EQ(x.expanded, y.expanded);  // the same lists, so the same search
      }
    }
  }
}

TEST(FastPlanner, AWarmedUpPlannerGivesAFreshOnesLengths) {
  // The reach's boxes of what a corner sees must hold every point it sees,
  // also a D inside a row whose ray from the corner is cut just past D:
  // else a search skips the corner's straight segment to D (found on
  // random512-20-0, 2 queries of 1 780 longer than they should be).
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (int m = 0; m < 40; ++m) {
    const int w = 100 + int(60 * unit(rng)), h = 100 + int(60 * unit(rng));
    const ap::Grid grid = reference::random_grid(rng, w, h, 0.2);
    for (bool squeeze : {true, false}) {
      ap::Planner warm(grid, {ap::Method::fast, squeeze});
      warm.warm_up();
      for (int q = 0; q < 100; ++q) {
        // Endpoints at cell centres, as the .scen queries put them.
        const ap::Vec2 a(std::floor(unit(rng) * w) + 0.5, std::floor(unit(rng) * h) + 0.5), b(std::floor(unit(rng) * w) + 0.5, std::floor(unit(rng) * h) + 0.5);
        ap::Planner fresh(grid, {ap::Method::fast, squeeze});
        const ap::PlanResult want = fresh.plan(a, b), got = warm.plan(a, b);
        ASSERT_EQ(got.status, want.status);
        if (!want.found()) continue;
        ASSERT_NEAR(got.length, want.length, 1e-9) << "map " << m << " query " << q << (squeeze ? " squeeze" : " no squeeze");
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 2000);
}

TEST(FastPlanner, SearchStaysNearTheOptimalPath) {
  // Thousands of obstacle corners on the left; the query runs along the right.
  ap::Grid grid(200, 200, 1.0);
  for (int y = 1; y < 199; y += 3)
    for (int x = 1; x < 150; x += 3) grid.set(x, y, true);
  grid.set(180, 100, true);  // one obstacle on the straight line
  ap::Planner planner(grid);
  const ap::PlanResult r = planner.plan({180.5, 10}, {180.5, 190});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.length, std::hypot(0.5, 90.0) + 1 + std::hypot(0.5, 89.0), 1e-9);  // along a side of the one obstacle
  EXPECT_GT(r.vertices, 3000u);
  EXPECT_LE(r.expanded, 4u);  // the A* key keeps the search off the cluttered half
}

// S below a wall of pockets, D above it: the way runs through the gap at
// the right. The teeth between the pockets face D, so a plain A* tries them;
// once every list down a pocket is known, its edges carry the box of all
// they can lead to, and D is outside it.
const char* const kPockets =
    "..........................\n"
    "########################..\n"
    "#.#.#.#.#.#.#.#.#.#.#.#...\n"
    "#.#.#.#.#.#.#.#.#.#.#.#...\n"
    "#.#.#.#.#.#.#.#.#.#.#.#...\n"
    "..........................\n"
    "..........................\n";

TEST(FastPlanner, WarmUpSkipsPocketsThatCannotLeadToD) {
  const ap::Grid grid = ap::Grid::parse_ascii(kPockets, "pockets");
  const ap::Vec2 s(0.5, 0.5), d(0.5, 6.5);
  ap::Planner warm(grid), cold(grid);
  warm.warm_up();
  const ap::PlanResult a = warm.plan(s, d), b = cold.plan(s, d);
  ASSERT_TRUE(a.found());
  ASSERT_TRUE(b.found());
  const reference::Graph ref(reference::Map::from(grid), true);
  EXPECT_NEAR(a.length, ref.shortest(s, d), 1e-9);
  EXPECT_NEAR(b.length, a.length, 1e-9);
  EXPECT_LT(a.expanded, b.expanded);  // the cold planner's cones try the teeth
  EXPECT_LE(a.expanded, 4u);
}

TEST(FastPlanner, AColdPlannerSkipsThePocketsOnceItsQueriesHaveCachedThem) {
  // No warm_up: the lists come from the queries' own second expansions, and
  // the reach is computed from them once they cover half the corners.
  const ap::Grid grid = ap::Grid::parse_ascii(kPockets, "pockets");
  const ap::Vec2 s(0.5, 0.5), d(0.5, 6.5);
  ap::Planner warm(grid), cold(grid);
  warm.warm_up();
  const ap::PlanResult want = warm.plan(s, d);
  const std::size_t first = cold.plan(s, d).expanded;
  // Queries from the back of every pocket out to D, twice each.
  for (int k = 0; k < 2; ++k)
    for (int x = 1; x < 23; x += 2) cold.plan({x + 0.5, 4.5}, d);
  const ap::PlanResult got = cold.plan(s, d);
  ASSERT_TRUE(got.found());
  EXPECT_NEAR(got.length, want.length, 1e-9);
  EXPECT_GT(first, want.expanded);
  EXPECT_EQ(got.expanded, want.expanded);
}

TEST(FastPlanner, UnreachableIsAStatus) {
  const ap::Grid grid = ap::Grid::parse_ascii("..#..\n..#..\n..#..\n", "split");
  ap::Planner planner(grid);
  const ap::PlanResult r = planner.plan({0.5, 0.5}, {4.5, 0.5});
  EXPECT_EQ(r.status, ap::Status::unreachable);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.waypoints.empty());
}
