// Rotated planes pivoted at the source (planner/src/plane.cpp).
#include "autodrone/planner/plane.hpp"
#include "failing_new.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <set>
#include <utility>

namespace autodrone::planner {
namespace {

std::set<std::pair<int, int>> blocked_cells(const Grid& g) {
  std::set<std::pair<int, int>> out;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.blocked(x, y)) out.insert({x, y});
  return out;
}

TEST(TiltedPlane, RotatesAboutTheLineFromSToD) {
  // S -> D along +x at one altitude: the flattest plane is that altitude; at
  // +45 degrees the side to the left (+y) goes up by a metre a metre.
  const Vec3 s(0, 0, 1.5), d(3, 0, 1.5);
  EXPECT_DOUBLE_EQ(TiltedPlane::through(s, d, 0).z_at({2, 7}), 1.5);
  const TiltedPlane p = TiltedPlane::through(s, d, 45);
  EXPECT_NEAR(p.z_at({1, 1}), 2.5, 1e-12);
  EXPECT_NEAR(p.z_at({9, -1}), 0.5, 1e-12);
  EXPECT_NEAR(p.tilt_rad(), std::numbers::pi / 4, 1e-12);
  // Plane coordinates are isometric: u along x, v up the slope.
  const Vec2 uv = p.coords({2, 1, 2.5});
  EXPECT_NEAR(uv.x(), 2, 1e-12);
  EXPECT_NEAR(uv.y(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR((p.at(uv) - Vec3(2, 1, 2.5)).norm(), 0, 1e-12);
  // Both endpoints lie on every rotated plane.
  const Vec3 a(1, 2, 10), b(40, -7, 25);
  for (double angle : {-30.0, -5.0, 0.0, 15.0, 30.0}) {
    const TiltedPlane q = TiltedPlane::through(a, b, angle);
    EXPECT_NEAR(q.z_at(a.head<2>()), a.z(), 1e-9) << angle;
    EXPECT_NEAR(q.z_at(b.head<2>()), b.z(), 1e-9) << angle;
  }
  EXPECT_THROW(TiltedPlane::through(a, Vec3(1, 2, 50), 0), std::invalid_argument);
}

TEST(PlaneCut, MatchesHandComputedCellsOnATinyPrismWorld) {
  // 3 x 3 cells of 1 m; one prism of 2.5 m at cell (1, 1). The plane
  // z = 1.5 + y (S = (0, 0, 1.5), D = (3, 0, 1.5), 45 degrees): cell (i, j) of
  // its 1 m grid covers x in [i, i + 1], y in [j, j + 1] / sqrt 2, and runs at
  // z >= 1.5 + j / sqrt 2 there.
  //   j = 0: y in [0, 0.71], z >= 1.50: under nothing taller.
  //   j = 1: y in [0.71, 1.41], z >= 2.21: below the prism's 2.5 over x in [1, 2].
  //   j = 2: y in [1.41, 2.12], z >= 2.91: above it (but within 0.5 m of its top).
  //   j = 3: y in [2.12, 2.83], z in [3.62, 4.33], at its centre 3.97.
  //   j = 4: y in [2.83, 3.54]: partly off the map, so blocked.
  Grid map(3, 3, 1.0);
  map.set(1, 1, true, 2.5);
  const TiltedPlane plane = TiltedPlane::through({0, 0, 1.5}, {3, 0, 1.5}, 45);
  PlaneCutDef def;
  def.cell_m = 1.0;
  def.ceiling_m = 100;
  PlaneCut cut = cut_plane(map, plane, def);
  ASSERT_EQ(cut.grid.width(), 3);
  ASSERT_EQ(cut.grid.height(), 5);
  using Cells = std::set<std::pair<int, int>>;
  EXPECT_EQ(blocked_cells(cut.grid), (Cells{{1, 1}, {0, 4}, {1, 4}, {2, 4}}));
  // Half a metre kept above tops: j = 2 over the prism is too low now.
  def.vertical_clearance_m = 0.5;
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{1, 1}, {1, 2}, {0, 4}, {1, 4}, {2, 4}}));
  // A ceiling of 3.9 m: row 3's centre (3.97 m) is above it, row 2's (3.27 m) is not.
  def.vertical_clearance_m = 0;
  def.ceiling_m = 3.9;
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{1, 1}, {0, 3}, {1, 3}, {2, 3}, {0, 4}, {1, 4}, {2, 4}}));
  // A floor of 2 m: row 0's centre (1.85 m) is below it, row 1's (2.56 m) is not.
  def.ceiling_m = 100;
  def.floor_m = 2;
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{0, 0}, {1, 0}, {2, 0}, {1, 1}, {0, 4}, {1, 4}, {2, 4}}));
  // A mover's prism of 3 m over x in [0, 0.5], y in [1.5, 2]: cell (0, 2) (z >= 2.91) is below its top.
  def.floor_m = 0;
  def.extra.push_back({{{0, 1.5}, {0.5, 1.5}, {0.5, 2}, {0, 2}}, 3.0});
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{1, 1}, {0, 2}, {0, 4}, {1, 4}, {2, 4}}));
  // A prism in the air (a drone), from 3.0 m to 3.5 m over x in [1.2, 1.8], y in [1.6, 2.0].
  def.extra = {{{{1.2, 1.6}, {1.8, 1.6}, {1.8, 2.0}, {1.2, 2.0}}, 3.5, 3.0}};
  // Over y in [1.6, 2.0] the plane is at 3.1..3.5 m: cell (1, 2) (y in [1.41, 2.12]) meets the span.
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{1, 1}, {1, 2}, {0, 4}, {1, 4}, {2, 4}}));
  def.extra = {{{{1.2, 1.6}, {1.8, 1.6}, {1.8, 2.0}, {1.2, 2.0}}, 2.5, 2.0}};  // below the plane there: no cell
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{1, 1}, {0, 4}, {1, 4}, {2, 4}}));
  // Round the drone itself the extra prisms block nothing (it must be able to start); the map still does.
  def.extra = {{{{1.2, 1.6}, {1.8, 1.6}, {1.8, 2.0}, {1.2, 2.0}}, 3.5, 3.0}};
  def.keep_free_centre = plane.at(Vec2(1.5, 2.5));  // the centre of cell (1, 2)
  def.keep_free_radius_m = 0.5;
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{1, 1}, {0, 4}, {1, 4}, {2, 4}}));
  def.keep_free_centre = plane.at(Vec2(1.5, 1.5));  // over the prism on the map
  EXPECT_EQ(blocked_cells(cut_plane(map, plane, def).grid), (Cells{{1, 1}, {1, 2}, {0, 4}, {1, 4}, {2, 4}}));
}

TEST(PlaneCut, AHorizontalPlaneIsTheLayerCellForCell) {
  Grid map(6, 4, 2.0);
  map.set(2, 1, true, 40);
  map.set(3, 2, true, 20);
  map.set(5, 3, true);
  PlaneCutDef def;
  def.cell_m = 2.0;
  const PlaneCut cut = cut_plane(map, TiltedPlane::through({3, 3, 30}, {9, 5, 30}, 0), def);
  EXPECT_EQ(blocked_cells(cut.grid), blocked_cells(map.at_altitude(30)));
  EXPECT_EQ(cut.grid.width(), map.width());
  EXPECT_EQ(cut.grid.height(), map.height());
}

// Every sample of the path keeps the clearances: no obstacle top (plus the
// vertical clearance) above the plane within the horizontal clearance of it.
void expect_clear_of_prisms(const Grid& map, const PlanesResult& r, const TiltedPlane& plane, double clearance, double vc) {
  const double c = map.cell_size();
  for (std::size_t k = 0; k + 1 < r.waypoints.size(); ++k) {
    const Vec3 a = r.waypoints[k], b = r.waypoints[k + 1];
    const int n = 1 + static_cast<int>((b - a).norm() / 0.05);
    for (int s = 0; s <= n; ++s) {
      const Vec3 p = a + (b - a) * (static_cast<double>(s) / n);
      EXPECT_NEAR(plane.z_at(p.head<2>()), p.z(), 1e-6) << "off the plane";
      for (int y = static_cast<int>(std::floor((p.y() - clearance) / c)); y <= static_cast<int>(std::floor((p.y() + clearance) / c)); ++y)
        for (int x = static_cast<int>(std::floor((p.x() - clearance) / c)); x <= static_cast<int>(std::floor((p.x() + clearance) / c)); ++x) {
          if (!map.inside(x, y) || !map.blocked(x, y)) continue;
          // The point of the cell's square nearest to p, and the plane over it.
          const Vec2 q(std::clamp(p.x(), x * c, (x + 1) * c), std::clamp(p.y(), y * c, (y + 1) * c));
          if ((q - p.head<2>()).norm() >= clearance - 1e-6) continue;
          EXPECT_LE(map.obstacle_height(x, y) + vc, plane.z_at(q) + 1e-6)
              << "at (" << p.x() << ", " << p.y() << ", " << p.z() << ") under cell " << x << "," << y;
        }
    }
  }
}

// A tower taller than the airspace across the straight line, and low blocks
// a plane can fly over: S at 30 m, D at 45 m.
std::pair<Grid, PlanesQuery> tower_world() {
  Grid map(60, 40, 1.0);
  for (int y = 10; y < 30; ++y)
    for (int x = 28; x < 32; ++x) map.set(x, y, true);  // the tower
  for (int y = 0; y < 40; ++y)
    for (int x = 10; x < 14; ++x) map.set(x, y, true, 33);  // a wall a plane tilted enough flies over
  for (int y = 30; y < 40; ++y)
    for (int x = 40; x < 50; ++x) map.set(x, y, true, 52);
  PlanesQuery q;
  q.from = {3, 20, 30};
  q.to = {57, 20, 45};
  q.cut.cell_m = 1.0;
  q.cut.floor_m = 20;
  q.cut.ceiling_m = 80;
  q.cut.vertical_clearance_m = 1.0;
  q.clearance_m = 0.9;
  return {std::move(map), q};
}

TEST(PlanesPlanner, APathOnAPlaneNeverPassesBelowAnObstaclesTop) {
  const auto [map, q] = tower_world();
  const PlanesResult r = plan_on_planes(map, q);
  ASSERT_TRUE(r.found()) << r.reason;
  EXPECT_EQ(r.planes, 13);
  EXPECT_GT(r.feasible, 0);
  EXPECT_GT(r.waypoints.size(), 2u);  // round the tower
  EXPECT_EQ(r.waypoints.front(), q.from);
  EXPECT_EQ(r.waypoints.back(), q.to);
  EXPECT_GE(r.length, (q.to - q.from).norm());
  expect_clear_of_prisms(map, r, TiltedPlane::through(q.from, q.to, r.angle_deg), q.clearance_m, q.cut.vertical_clearance_m);
}

// Memory that runs out anywhere in the planes' search is never taken for a
// missing path: cutting a plane or building its planner throws
// std::bad_alloc, a plane's query gives out_of_memory (the planes after it
// untried), and a search that ran short of nothing finds the path.
TEST(PlanesPlanner, MemoryRunningOutIsNoAnswerNeverNoPath) {
  const auto [map, q] = tower_world();
  const PlanesResult want = plan_on_planes(map, q);
  ASSERT_TRUE(want.found()) << want.reason;
  int threw = 0, no_answer = 0;
  for (long k = 0;; k += 1 + k / 4) {
    test_support::fail_allocation_after(k);
    PlanesResult r;
    bool thrown = false;
    try {
      r = plan_on_planes(map, q);
    } catch (const std::bad_alloc&) {
      thrown = true;
    }
    const bool failed = test_support::allocation_failed();
    test_support::fail_allocation_after(-1);
    if (thrown) { ++threw; continue; }
    if (!failed) {
      ASSERT_TRUE(r.found()) << "allocation " << k << ": " << r.reason;
      EXPECT_EQ(r.length, want.length);
      break;
    }
    ++no_answer;
    ASSERT_EQ(r.status, Status::out_of_memory) << "allocation " << k << ": " << r.reason;
    EXPECT_TRUE(r.waypoints.empty());
    EXPECT_NE(r.reason.find("out of memory"), std::string::npos) << r.reason;
  }
  EXPECT_GT(threw, 0);
  EXPECT_GT(no_answer, 0);
}

TEST(PlanesPlanner, WithEveryObstacleTallerThanTheAirspacePlanesReduceToTheFlatLayer) {
  Grid map(50, 30, 2.0);
  for (int y = 3; y < 25; ++y) map.set(12, y, true);
  for (int y = 5; y < 30; ++y) map.set(30, y, true);
  for (int x = 20; x < 26; ++x) map.set(x, 12, true);
  PlanesQuery q;
  q.from = {3, 5, 30};
  q.to = {95, 55, 30};
  q.cut.cell_m = 2.0;
  q.cut.floor_m = 10;
  q.cut.ceiling_m = 90;
  q.clearance_m = 1.4;
  const PlanesResult r = plan_on_planes(map, q);
  ASSERT_TRUE(r.found()) << r.reason;
  PlannerDef flat;
  flat.clearance_m = 1.4;
  const PlanResult layer = Planner(map, flat).plan(q.from.head<2>(), q.to.head<2>());
  ASSERT_TRUE(layer.found());
  EXPECT_EQ(r.angle_deg, 0);
  EXPECT_NEAR(r.length, layer.length, 1e-6);
  ASSERT_EQ(r.waypoints.size(), layer.waypoints.size());
  for (std::size_t k = 0; k < layer.waypoints.size(); ++k) {
    EXPECT_NEAR((r.waypoints[k].head<2>() - layer.waypoints[k]).norm(), 0, 1e-6);
    EXPECT_NEAR(r.waypoints[k].z(), 30, 1e-9);
  }
}

TEST(PlanesPlanner, ADestinationOnARoofEndsOnTheRoof) {
  // A 38 m building with its pad at 41.5 m; S at 30 m, 55 m away.
  Grid map(80, 20, 1.0);
  for (int y = 6; y < 14; ++y)
    for (int x = 60; x < 66; ++x) map.set(x, y, true, 38);
  for (int y = 0; y < 20; ++y)
    if (y < 8 || y > 11) map.set(30, y, true);  // a gap in a tall wall on the way
  PlanesQuery q;
  q.from = {7.5, 10, 30};
  q.to = {62.5, 10, 41.5};
  q.cut.cell_m = 1.0;
  q.cut.floor_m = 20;
  q.cut.ceiling_m = 80;
  q.cut.vertical_clearance_m = 1.0;
  q.clearance_m = 0.9;
  q.max_climb_slope = 0.25;
  q.max_descent_slope = 0.25;
  const PlanesResult r = plan_on_planes(map, q);
  ASSERT_TRUE(r.found()) << r.reason;
  const Vec3 end = r.waypoints.back();
  EXPECT_EQ(end, q.to);
  const int cx = static_cast<int>(end.x()), cy = static_cast<int>(end.y());
  EXPECT_TRUE(map.blocked(cx, cy));  // over the building
  EXPECT_GE(end.z(), map.obstacle_height(cx, cy));
  expect_clear_of_prisms(map, r, TiltedPlane::through(q.from, q.to, r.angle_deg), q.clearance_m, q.cut.vertical_clearance_m);
  // Through the gap: its waypoints stay within the gap's rows at the wall.
  for (std::size_t k = 0; k + 1 < r.waypoints.size(); ++k) {
    const Vec3 a = r.waypoints[k], b = r.waypoints[k + 1];
    if ((a.x() - 30.5) * (b.x() - 30.5) > 0) continue;
    const double y = a.y() + (b.y() - a.y()) * (30.5 - a.x()) / (b.x() - a.x());
    EXPECT_GT(y, 8.9);
    EXPECT_LT(y, 11.1);
  }
}

TEST(PlanesPlanner, ALegSteeperThanTheDroneMayClimbIsNotFeasible) {
  Grid map(40, 10, 1.0);
  PlanesQuery q;
  q.from = {2, 5, 30};
  q.to = {38, 5, 42};  // 12 m up over 36 m: a slope of 1/3
  q.cut.ceiling_m = 80;
  q.max_climb_slope = 0.25;
  PlanesResult r = plan_on_planes(map, q);
  EXPECT_EQ(r.status, Status::unreachable);
  EXPECT_NE(r.reason.find("too steep"), std::string::npos) << r.reason;
  q.max_climb_slope = 0.34;
  r = plan_on_planes(map, q);
  ASSERT_TRUE(r.found()) << r.reason;
  EXPECT_NEAR(r.length, (q.to - q.from).norm(), 1e-9);
  // Straight above S is no plane at all.
  q.to = {2, 5, 60};
  EXPECT_EQ(plan_on_planes(map, q).status, Status::invalid_endpoint);
}

}  // namespace
}  // namespace autodrone::planner
