#include "autodrone/planner/svg.hpp"

#include <gtest/gtest.h>

namespace ap = autodrone::planner;

static int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Svg, DrawsObstaclesPathDeflectionsAndEndpoints) {
  const ap::Grid grid = ap::Grid::parse_ascii("..#\n#..\n", "s");
  const std::string svg = ap::render_svg(grid, {{{{0, 0}, {1, 1}, {2, 1}, {3, 2}}}}, {400, true, "a & b"});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(count(svg, "<polyline"), 1);
  EXPECT_EQ(count(svg, "stroke=\"#1f5fd6\""), 2);  // two deflection points
  EXPECT_EQ(count(svg, ">S</text>"), 1);
  EXPECT_EQ(count(svg, ">D</text>"), 1);
  EXPECT_NE(svg.find("a &amp; b"), std::string::npos);
  EXPECT_EQ(count(svg, "fill=\"#9a9a9a\""), 1);  // the obstacle group
}
