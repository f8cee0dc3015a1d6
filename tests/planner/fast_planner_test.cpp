#include "autodrone/planner/planner.hpp"

#include <gtest/gtest.h>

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

TEST(FastPlanner, EdgesAreBuiltLazilyAndCached) {
  ap::Grid grid(64, 64, 1.0);
  for (int y = 4; y < 60; y += 6)
    for (int x = 4; x < 60; x += 6) grid.set(x, y, true);
  ap::Planner planner(grid);
  // First expansion of a corner scans only its taut wedge and caches nothing;
  // the second expansion builds and caches its full edge list.
  const ap::PlanResult first = planner.plan({0.5, 0.5}, {63.5, 40.5});
  ASSERT_TRUE(first.found());
  EXPECT_EQ(first.edges, 0u);
  const ap::PlanResult second = planner.plan({0.5, 0.5}, {63.5, 40.5});
  EXPECT_GT(second.edges, 0u);
  const ap::PlanResult third = planner.plan({0.5, 0.5}, {63.5, 40.5});
  EXPECT_EQ(third.edges, second.edges);  // nothing new to build
  EXPECT_EQ(second.length, first.length);
  EXPECT_EQ(third.length, first.length);
  planner.warm_up();
  const ap::PlanResult warm = planner.plan({0.5, 0.5}, {63.5, 40.5});
  EXPECT_GE(warm.edges, third.edges);
  EXPECT_EQ(warm.length, first.length);
}

TEST(FastPlanner, UnreachableIsAStatus) {
  const ap::Grid grid = ap::Grid::parse_ascii("..#..\n..#..\n..#..\n", "split");
  ap::Planner planner(grid);
  const ap::PlanResult r = planner.plan({0.5, 0.5}, {4.5, 0.5});
  EXPECT_EQ(r.status, ap::Status::unreachable);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.waypoints.empty());
}
