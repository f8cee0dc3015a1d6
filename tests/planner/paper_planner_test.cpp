#include "autodrone/planner/planner.hpp"

#include <gtest/gtest.h>

namespace ap = autodrone::planner;

TEST(PaperPlanner, CornersSharedByFourObstacleCellsAreMarked) {
  // 3x3 obstacle: 16 corners, the 4 interior ones are marked and skipped.
  const ap::Grid grid = ap::Grid::parse_ascii(".....\n.###.\n.###.\n.###.\n.....\n", "block");
  ap::Planner planner(grid, {ap::Method::paper});
  const ap::PlanResult r = planner.plan({0, 0}, {5, 5});
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.vertices, 12u + 2u);
  EXPECT_NEAR(r.length, std::sqrt(1.0 + 16.0) * 2, 1e-12);
}

TEST(PaperPlanner, AgreesWithFastOnTheFourCases) {
  // Vertical, horizontal, 45-degree and generic legs on one map.
  const ap::Grid grid = ap::Grid::parse_ascii(
      "..........\n"
      ".##...#...\n"
      ".##..##...\n"
      "......#.#.\n"
      "..#.....#.\n"
      "..#..##...\n"
      "..........\n", "cases");
  ap::Planner paper(grid, {ap::Method::paper});
  ap::Planner fast(grid, {ap::Method::fast});
  for (double sx = 0; sx <= 10; sx += 1)
    for (double sy = 0; sy <= 7; sy += 1)
      for (double dx : {0.0, 3.0, 5.0, 9.0, 10.0})
        for (double dy : {0.0, 2.0, 4.0, 7.0}) {
          const ap::PlanResult a = paper.plan({sx, sy}, {dx, dy}), b = fast.plan({sx, sy}, {dx, dy});
          ASSERT_EQ(a.status, b.status) << sx << "," << sy << " -> " << dx << "," << dy;
          if (a.found()) {
            ASSERT_NEAR(a.length, b.length, 1e-9) << sx << "," << sy << " -> " << dx << "," << dy;
          }
        }
}

TEST(PaperPlanner, UpdateRebuilds) {
  ap::Grid grid(6, 6, 1.0);
  ap::Planner planner(grid, {ap::Method::paper});
  EXPECT_NEAR(planner.plan({0, 3}, {6, 3}).length, 6.0, 1e-12);
  std::vector<ap::CellChange> wall;
  for (int y = 0; y < 5; ++y) wall.push_back({{3, y}, true, 1e9});
  planner.update(wall);
  // Over the one-cell wall's top: (0,3) -> (3,5) -> (4,5) -> (6,3).
  EXPECT_NEAR(planner.plan({0, 3}, {6, 3}).length, std::sqrt(13.0) + 1.0 + std::sqrt(8.0), 1e-12);
}
