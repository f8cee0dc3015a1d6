#include "autodrone/planner/grid.hpp"

#include <gtest/gtest.h>

namespace ap = autodrone::planner;

TEST(Grid, MovingAiFirstLineIsTheTopRow) {
  const ap::Grid g = ap::Grid::parse_movingai("type octile\nheight 2\nwidth 3\nmap\n@.G\n.TS\n", "t.map");
  EXPECT_EQ(g.width(), 3);
  EXPECT_EQ(g.height(), 2);
  EXPECT_TRUE(g.blocked(0, 1));   // '@' top-left
  EXPECT_FALSE(g.blocked(2, 1));  // 'G' free
  EXPECT_TRUE(g.blocked(1, 0));   // 'T'
  EXPECT_FALSE(g.blocked(2, 0));  // 'S' free
  EXPECT_TRUE(g.blocked(-1, 0));  // outside counts as blocked
  EXPECT_TRUE(g.blocked(3, 0));
}

TEST(Grid, MovingAiErrorsNameFileAndLine) {
  try {
    ap::Grid::parse_movingai("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "bad.map");
    FAIL();
  } catch (const ap::MapError& e) {
    EXPECT_STREQ(e.what(), "bad.map:6: line has 2 cells, header says width 3");
  }
  EXPECT_THROW(ap::Grid::parse_movingai("type octile\nheight x\nwidth 3\nmap\n", "h.map"), ap::MapError);
  EXPECT_THROW(ap::Grid::parse_movingai("type octile\nheight 3\nwidth 3\nmap\n...\n", "n.map"), ap::MapError);
}

TEST(Grid, AsciiHeightsAndErrors) {
  const ap::Grid g = ap::Grid::parse_ascii("3.\n.#\n", "a", 2.0, 55.0);
  EXPECT_DOUBLE_EQ(g.obstacle_height(0, 1), 30.0);
  EXPECT_DOUBLE_EQ(g.obstacle_height(1, 0), 55.0);
  EXPECT_DOUBLE_EQ(g.obstacle_height(1, 1), 0.0);
  EXPECT_DOUBLE_EQ(g.width_m(), 4.0);
  try {
    ap::Grid::parse_ascii("..\n.?\n", "b.txt");
    FAIL();
  } catch (const ap::MapError& e) {
    EXPECT_STREQ(e.what(), "b.txt:2: column 2: unknown cell character '?'");
  }
  EXPECT_THROW(ap::Grid::parse_ascii("..\n...\n", "c"), ap::MapError);
}

TEST(Grid, PolygonBlocksCellsOverlappingItsConvexHull) {
  // A concave "L": its hull is the triangle (0,0),(4,0),(0,4) in metres, p = 1.
  const ap::Grid g = ap::Grid::from_polygons(6, 5, 1.0, {{{{0, 0}, {4, 0}, {1, 1}, {0, 4}}, 20.0}});
  EXPECT_EQ(g.width(), 6);
  EXPECT_EQ(g.height(), 5);
  EXPECT_TRUE(g.blocked(1, 1));   // inside the hull, outside the L's notch
  EXPECT_TRUE(g.blocked(2, 1));   // hull edge x + y = 4 passes through cell (2,1)
  EXPECT_FALSE(g.blocked(2, 2));  // touches the hull edge only at the corner (2,2)
  EXPECT_FALSE(g.blocked(4, 0));  // touches at the vertex (4,0)
  EXPECT_DOUBLE_EQ(g.obstacle_height(0, 0), 20.0);
  EXPECT_EQ(g.blocked_count(), 10u);  // 4 + 3 + 2 + 1 cells under the triangle
}

TEST(Grid, AHugeFiniteCoordinateBlocksWhatItsHullCovers) {
  // Found by fuzz-polygon: a vertex at -6.5e164 m overflowed the cell range's int.
  const ap::Grid g = ap::Grid::from_polygons(4, 4, 1.0, {{{{-6.5e164, 0.5}, {3.5, 0.5}, {3.5, 1.5}}, 10.0}});
  EXPECT_TRUE(g.blocked(3, 0));
  EXPECT_TRUE(g.blocked(3, 1));
  EXPECT_FALSE(g.blocked(3, 3));
  // An area too big to grid is refused with its size, not allocated.
  try {
    ap::Grid::from_polygons(1e300, 10, 1.0, {});
    FAIL() << "a 1e300 m area was gridded";
  } catch (const ap::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 65536 a side"), std::string::npos) << e.what();
  }
}

TEST(Grid, PolygonAreaRoundsUp) {
  const ap::Grid g = ap::Grid::from_polygons(10.5, 3, 2.0, {});
  EXPECT_EQ(g.width(), 6);
  EXPECT_EQ(g.height(), 2);
}

TEST(Grid, AltitudeKeepsOnlyTallerObstacles) {
  const ap::Grid g = ap::Grid::parse_ascii("15#\n", "h");
  const ap::Grid at30 = g.at_altitude(30);
  EXPECT_FALSE(at30.blocked(0, 0));
  EXPECT_TRUE(at30.blocked(1, 0));
  EXPECT_TRUE(at30.blocked(2, 0));
}

TEST(Grid, InflationIsConservative) {
  ap::Grid g(7, 7, 1.0);
  g.set(3, 3, true);
  const ap::Grid r05 = g.inflated(0.5);  // the 8 neighbours touch the obstacle
  EXPECT_EQ(r05.blocked_count(), 9u);
  const ap::Grid r12 = g.inflated(1.2);  // plus cells (2, 0..1) away on each side: gap 1 < 1.2
  EXPECT_EQ(r12.blocked_count(), 21u);
  EXPECT_FALSE(r12.blocked(5, 5));        // (2, 2) away: gap sqrt(2) > 1.2
  const ap::Grid r15 = g.inflated(1.5);  // now (2, 2) away too: gap sqrt(2) < 1.5
  EXPECT_EQ(r15.blocked_count(), 25u);
  EXPECT_EQ(g.inflated(0), g);
}

TEST(Grid, ConvexHull) {
  const auto h = ap::convex_hull({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 0}});
  EXPECT_EQ(h.size(), 4u);
}

TEST(Grid, RefinedSplitsEveryCell) {
  const ap::Grid g = ap::Grid::parse_ascii("2.\n.#\n", "r", 3.0);
  const ap::Grid r = g.refined(3);
  EXPECT_EQ(r.width(), 6);
  EXPECT_DOUBLE_EQ(r.cell_size(), 1.0);
  EXPECT_EQ(r.blocked_count(), 18u);
  EXPECT_TRUE(r.blocked(0, 5));
  EXPECT_DOUBLE_EQ(r.obstacle_height(2, 3), 20.0);
  EXPECT_FALSE(r.blocked(3, 3));
  EXPECT_TRUE(r.blocked(5, 0));
  EXPECT_EQ(g.refined(1), g);
}
