#include "visibility.hpp"
#include "reference.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace ap = autodrone::planner;
namespace dt = autodrone::planner::detail;

TEST(Visibility, SegmentFreeMatchesReference) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  int tested = 0;
  for (int m = 0; m < 400; ++m) {
    const int w = 1 + int(10 * unit(rng)), h = 1 + int(10 * unit(rng));
    const ap::Grid g = reference::random_grid(rng, w, h, 0.4);
    const auto ref = reference::Map::from(g);
    for (bool squeeze : {true, false}) {
      const dt::Occupancy occ(g, squeeze);
      for (int q = 0; q < 50; ++q) {
        auto pick = [&]() -> ap::Vec2 {
          if (unit(rng) < 0.6) return {std::floor(unit(rng) * (w + 1)), std::floor(unit(rng) * (h + 1))};
          return {unit(rng) * w, unit(rng) * h};
        };
        const ap::Vec2 a = pick(), b = pick();
        ASSERT_EQ(dt::segment_free(occ, {a.x(), a.y()}, {b.x(), b.y()}), reference::segment_free(ref, a, b, squeeze))
            << "map " << m << " (" << a.x() << "," << a.y() << ")-(" << b.x() << "," << b.y() << ") squeeze " << squeeze;
        ++tested;
      }
    }
  }
  EXPECT_EQ(tested, 40000);
}

TEST(Visibility, ScanReportsExactlyTheVisibleLatticePoints) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int m = 0; m < 300; ++m) {
    const int w = 1 + int(14 * unit(rng)), h = 1 + int(14 * unit(rng));
    const ap::Grid g = reference::random_grid(rng, w, h, 0.45);
    const auto ref = reference::Map::from(g);
    for (bool squeeze : {true, false}) {
      const dt::Occupancy occ(g, squeeze);
      dt::LineNodes nodes;  // every lattice point is a node
      nodes.lines.resize(static_cast<std::size_t>(h) + 1);
      for (int Y = 0; Y <= h; ++Y)
        for (int X = 0; X <= w; ++X) nodes.lines[Y].push_back({X, static_cast<std::uint32_t>(Y * (w + 1) + X)});
      for (int q = 0; q < 4; ++q) {
        ap::Vec2 root = q < 2 ? ap::Vec2(std::floor(unit(rng) * (w + 1)), std::floor(unit(rng) * (h + 1)))
                              : ap::Vec2(std::floor(unit(rng) * w) + 0.5, std::floor(unit(rng) * h) + 0.5);
        if (!reference::point_free(ref, root, squeeze)) continue;
        std::set<std::uint32_t> seen;
        dt::scan_visible(occ, nodes, {root.x(), root.y()}, [&](std::uint32_t id, int, int) {
          ASSERT_TRUE(seen.insert(id).second) << "reported twice";
        });
        for (int Y = 0; Y <= h; ++Y)
          for (int X = 0; X <= w; ++X) {
            if (X == root.x() && Y == root.y()) continue;
            const bool want = reference::segment_free(ref, root, ap::Vec2(X, Y), squeeze);
            ASSERT_EQ(seen.count(static_cast<std::uint32_t>(Y * (w + 1) + X)) == 1, want)
                << "map " << m << " root (" << root.x() << "," << root.y() << ") point (" << X << "," << Y << ") squeeze " << squeeze;
          }
      }
    }
  }
}

TEST(Visibility, WedgeScanReportsTheVisiblePointsInsideTheWedge) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(0, 1);
  std::uniform_int_distribution<int> comp(-3, 3);
  int reported = 0;
  for (int m = 0; m < 300; ++m) {
    const int w = 1 + int(14 * unit(rng)), h = 1 + int(14 * unit(rng));
    const ap::Grid g = reference::random_grid(rng, w, h, 0.35);
    const auto ref = reference::Map::from(g);
    const dt::Occupancy occ(g, true);
    dt::LineNodes nodes;
    nodes.lines.resize(static_cast<std::size_t>(h) + 1);
    for (int Y = 0; Y <= h; ++Y)
      for (int X = 0; X <= w; ++X) nodes.lines[Y].push_back({X, static_cast<std::uint32_t>(Y * (w + 1) + X)});
    for (int q = 0; q < 6; ++q) {
      const ap::Vec2 root(std::floor(unit(rng) * (w + 1)), std::floor(unit(rng) * (h + 1)));
      if (!reference::point_free(ref, root, true)) continue;
      // A wedge of at most 180 degrees between two small integer directions.
      dt::Pt from{double(comp(rng)), double(comp(rng))}, to{double(comp(rng)), double(comp(rng))};
      if ((from.x == 0 && from.y == 0) || (to.x == 0 && to.y == 0)) continue;
      const double span = from.x * to.y - from.y * to.x;
      if (span < 0 || (span == 0 && from.x * to.x + from.y * to.y < 0)) continue;
      std::set<std::uint32_t> seen;
      dt::scan_wedge(occ, nodes, {root.x(), root.y()}, from, to, [&](std::uint32_t id, int, int) {
        ASSERT_TRUE(seen.insert(id).second) << "reported twice";
      });
      for (int Y = 0; Y <= h; ++Y)
        for (int X = 0; X <= w; ++X) {
          if (X == root.x() && Y == root.y()) continue;
          const double vx = X - root.x(), vy = Y - root.y();
          const double c1 = from.x * vy - from.y * vx, c2 = vx * to.y - vy * to.x;
          const bool inside = c1 >= 0 && c2 >= 0 && !(c1 == 0 && from.x * vx + from.y * vy < 0) &&
                              !(c2 == 0 && to.x * vx + to.y * vy < 0);
          const bool want = inside && reference::segment_free(ref, root, ap::Vec2(X, Y), true);
          ASSERT_EQ(seen.count(static_cast<std::uint32_t>(Y * (w + 1) + X)) == 1, want)
              << "map " << m << " root (" << root.x() << "," << root.y() << ") point (" << X << "," << Y << ") wedge (" << from.x
              << "," << from.y << ")->(" << to.x << "," << to.y << ")";
          reported += want;
        }
    }
  }
  EXPECT_GT(reported, 1000);
}
