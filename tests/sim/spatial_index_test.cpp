// Room: the spatial index. Items are found near a point, in a stable order,
// whatever the radius asked; positions off the area land in its border cells.
#include "spatial_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace autodrone::sim {
namespace {

std::vector<int> near(const SpatialIndex& index, const Vec2& p, double r) {
  std::vector<int> out;
  index.for_each_near(p, r, [&](int id) { out.push_back(id); });
  return out;
}

TEST(SpatialIndex, FindsTheItemsNearAPointAndSkipsTheInactive) {
  const std::vector<Vec2> at{{5, 5}, {95, 95}, {8, 4}, {500, -30}};
  SpatialIndex index(100, 100, 10);
  index.rebuild(at.size(), [](std::size_t i) { return i != 2; }, [&](std::size_t i) { return at[i]; });
  EXPECT_EQ(near(index, {6, 6}, 3), (std::vector<int>{0}));
  EXPECT_EQ(near(index, {96, 96}, 1), (std::vector<int>{1}));
  // Off the area: indexed in its border cell (x = 100, y = 0 here).
  EXPECT_EQ(near(index, {100, 0}, 1), (std::vector<int>{3}));
}

// Found by fuzz-scenario: a radius of 5.6e127 m was converted to int (undefined behaviour).
TEST(SpatialIndex, AHugeOrNotANumberRadiusIsClamped) {
  const std::vector<Vec2> at{{5, 5}, {95, 95}};
  SpatialIndex index(100, 100, 10);
  index.rebuild(at.size(), [](std::size_t) { return true; }, [&](std::size_t i) { return at[i]; });
  EXPECT_EQ(near(index, {50, 50}, 5.6e127), (std::vector<int>{0, 1}));
  EXPECT_EQ(near(index, {50, 50}, std::numeric_limits<double>::infinity()), (std::vector<int>{0, 1}));
  EXPECT_EQ(near(index, {5, 5}, std::nan("")), (std::vector<int>{0}));
}

}  // namespace
}  // namespace autodrone::sim
