#include "autodrone/planner/scen.hpp"

#include <gtest/gtest.h>

namespace ap = autodrone::planner;

TEST(Scen, TheCurrentFormWithTabs) {
  const auto q = ap::parse_scen("version 1\n0\tarena.map\t49\t49\t1\t11\t1\t12\t1.00000000\n3\tarena.map\t49\t49\t20\t5\t30\t40\t38.12\n", "a.scen");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].line, 2);
  EXPECT_EQ(q[0].map, "arena.map");
  EXPECT_EQ(q[1].bucket, 3);
  EXPECT_EQ(q[1].start, (ap::Cell{20, 5}));
  EXPECT_EQ(q[1].goal, (ap::Cell{30, 40}));
  EXPECT_DOUBLE_EQ(q[1].optimal, 38.12);
  // Endpoints as cell centres, y flipped to the grid's upward frame, scaled by the cell size.
  const auto [from, to] = ap::scen_endpoints(q[1], 2.0);
  EXPECT_DOUBLE_EQ(from.x(), 41.0);
  EXPECT_DOUBLE_EQ(from.y(), (49 - 1 - 5 + 0.5) * 2.0);
  EXPECT_DOUBLE_EQ(to.y(), (49 - 1 - 40 + 0.5) * 2.0);
}

TEST(Scen, TheOlderFormWithSpacesAndLooseEnds) {
  // Baldur's Gate II's sets: "version 1.0", fields between runs of spaces;
  // Windows line ends, blank lines, trailing spaces, no final newline.
  const auto q = ap::parse_scen("version 1.0\r\n\r\n0 AR0011SR.map  512 512 279 164 285 167   6.41421356\r\n\n1 AR0011SR.map 512 512 1 2 3 4 2.8 \n\n", "bg.scen");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].line, 3);
  EXPECT_EQ(q[0].map, "AR0011SR.map");
  EXPECT_EQ(q[0].width, 512);
  EXPECT_DOUBLE_EQ(q[0].optimal, 6.41421356);
  EXPECT_EQ(q[1].line, 5);
  EXPECT_EQ(ap::parse_scen("0 m.map 4 4 0 0 3 3 4.24", "novers.scen").size(), 1u);  // no version line, no newline
  EXPECT_TRUE(ap::parse_scen("version 1\n\n\n", "empty.scen").empty());
}

TEST(Scen, ErrorsNameTheLineAndWhatIsWrong) {
  auto why = [](const char* text) {
    try {
      ap::parse_scen(text, "bad.scen");
    } catch (const ap::MapError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(why("version 1\n0\tm.map\t4\t4\t0\t0\t3\n"),
            "bad.scen:2: expected 9 fields (bucket, map, width, height, start x, start y, goal x, goal y, optimal length), got 7");
  EXPECT_EQ(why("version 1\n0\tm.map\t4\tfour\t0\t0\t3\t3\t4.2\n"), "bad.scen:2: the map height is not a number: \"four\"");
  EXPECT_EQ(why("version 1\n0\tm.map\t4\t4\t0\t0\t4\t3\t4.2\n"), "bad.scen:2: cell (4, 3) lies outside its 4 x 4 map");
  EXPECT_THROW(ap::load_scen("/nonexistent/x.scen"), ap::MapError);
  const ap::Grid g(5, 4, 1.0);
  EXPECT_THROW(ap::check_scen_matches(ap::parse_scen("0 m.map 4 4 0 0 3 3 4.2", "s.scen"), g, "s.scen"), ap::MapError);
}
