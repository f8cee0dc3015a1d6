#include "autodrone/planner/planner.hpp"
#include "failing_new.hpp"
#include "reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <new>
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

// A warm-up that runs out of memory anywhere throws and leaves a planner
// that answers every query as a fresh one does. One that fails making the
// lists (the scans, the mirror, the sorts) keeps none of them and counts no
// edge; one that fails after (the reach, the landmarks) keeps them all.
// On one thread, and on three, where the helpers' own allocations (each
// thread's state) fail too: a warm-up that cannot start a helper goes on
// with those it has (until 2026-12-25 a failure at the second helper left
// the first one joinable, and the unwinding ended the program).
TEST(FastPlanner, AWarmUpThatRunsOutOfMemoryLeavesAColdPlanner) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(0, 1);
  const int w = 40, h = 30;
  const ap::Grid grid = reference::random_grid(rng, w, h, 0.15);
  std::vector<std::pair<ap::Vec2, ap::Vec2>> queries;
  for (int q = 0; q < 20; ++q) queries.push_back({{unit(rng) * w, unit(rng) * h}, {std::floor(unit(rng) * (w + 1)), std::floor(unit(rng) * (h + 1))}});
  for (const unsigned threads : {1u, 3u})
    for (bool squeeze : {true, false}) {
      ap::Planner fresh(grid, {ap::Method::fast, squeeze});
      std::vector<double> want;
      for (const auto& [a, b] : queries) want.push_back(fresh.plan(a, b).length);
      int failed = 0, whole = 0;
      for (long k = 0;; k += 1 + k / 8) {
        ap::Planner p(grid, {ap::Method::fast, squeeze});
        test_support::fail_allocation_after(k);
        bool threw = false;
        try {
          p.warm_up(threads);
        } catch (const std::bad_alloc&) {
          threw = true;
        }
        const bool hit = test_support::allocation_failed();
        test_support::fail_allocation_after(-1);
        if (!hit) break;
        ++failed;
        const ap::PlannerStats st = p.stats();
        const std::string at = "failing at allocation " + std::to_string(k) + ", squeeze " + std::to_string(squeeze) + ", threads " + std::to_string(threads);
        // Only a helper that could not start is no failure of the warm-up:
        // its lists are then all made.
        if (!threw) {
          ++whole;
          ASSERT_EQ(st.lists, st.nodes) << at;
        }
        ASSERT_TRUE(st.lists == 0 || st.lists == st.nodes) << st.lists << " of " << st.nodes << " lists, " << at;
        if (st.lists == 0) ASSERT_EQ(st.edges, 0u) << at;
        else ASSERT_GT(st.edges, 0u) << at;
        for (std::size_t q = 0; q < queries.size(); ++q) ASSERT_EQ(p.plan(queries[q].first, queries[q].second).length, want[q]) << at << ", query " << q;
      }
      EXPECT_GT(failed, 20);  // the sweep reached far into the warm-up
      if (threads > 1) EXPECT_GT(whole, 0);  // and a helper's start (its state's allocation)
      else EXPECT_EQ(whole, 0);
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

// Rooms of `side` cells a side, one door in each wall between two and a
// `clutter` share of their cells blocked: long detours, where the straight
// line to D says little (16room_000's kind).
ap::Grid rooms_grid(std::mt19937_64& rng, int rooms, int side, double clutter) {
  const int n = rooms * side + 1;
  ap::Grid g(n, n, 1.0);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (x % side == 0 || y % side == 0 || unit(rng) < clutter) g.set(x, y, true);
  std::uniform_int_distribution<int> door(1, side - 2);
  for (int a = 0; a < rooms; ++a)
    for (int b = 0; b + 1 < rooms; ++b) {
      g.set((b + 1) * side, a * side + door(rng), false);  // between rooms (b, a) and (b + 1, a)
      g.set(a * side + door(rng), (b + 1) * side, false);  // between rooms (a, b) and (a, b + 1)
    }
  return g;
}

// Queries between random cell centres (rows y0 and above) on two planners
// warmed up with and without landmarks: their statuses and lengths must
// agree. Returns the expansions of each over the queries found.
struct LandmarkComparison {
  std::size_t expanded_with = 0, expanded_without = 0;
  int found = 0;
};
LandmarkComparison compare_landmarks(const ap::Grid& grid, bool squeeze, std::mt19937_64& rng, int queries, int y0 = 0) {
  std::uniform_real_distribution<double> unit(0, 1);
  ap::Planner with(grid, {ap::Method::fast, squeeze, 0.0, 8}), without(grid, {ap::Method::fast, squeeze, 0.0, 0});
  with.warm_up();
  without.warm_up();
  EXPECT_EQ(with.stats().landmarks, 8);
  EXPECT_EQ(without.stats().landmarks, 0);
  const int w = grid.width(), h = grid.height() - y0;
  LandmarkComparison c;
  for (int q = 0; q < queries; ++q) {
    const ap::Vec2 a(std::floor(unit(rng) * w) + 0.5, y0 + std::floor(unit(rng) * h) + 0.5), b(std::floor(unit(rng) * w) + 0.5, y0 + std::floor(unit(rng) * h) + 0.5);
    const ap::PlanResult x = with.plan(a, b), y = without.plan(a, b);
    EXPECT_EQ(x.status, y.status) << "query " << q;
    if (!x.found() || !y.found()) continue;
    EXPECT_NEAR(x.length, y.length, 1e-9) << "query " << q;
    c.expanded_with += x.expanded;
    c.expanded_without += y.expanded;
    ++c.found;
  }
  return c;
}

TEST(FastPlanner, LandmarksKeepEveryLengthAndSpareExpansionsOnRooms) {
  std::mt19937_64 rng(45);
  const ap::Grid grid = rooms_grid(rng, 10, 16, 0.08);
  for (bool squeeze : {true, false}) {
    const LandmarkComparison c = compare_landmarks(grid, squeeze, rng, 300);
    EXPECT_GT(c.found, 150);
    // Measured: about 0.4 of the expansions on such rooms (16room_000: 244 of 532).
    EXPECT_LT(c.expanded_with * 10, c.expanded_without * 7) << c.expanded_with << " against " << c.expanded_without;
  }
}

TEST(FastPlanner, LandmarksAreLeftOutOnOpenRandomGround) {
  // Short detours (ways between nearby corners a few per cent longer than
  // the straight line): the search's straight line is close already, and
  // the landmarks' Dijkstras would cost the most here. None are built, so
  // the same corners are expanded either way.
  std::mt19937_64 rng(46);
  std::uniform_real_distribution<double> unit(0, 1);
  const ap::Grid grid = reference::random_grid(rng, 150, 150, 0.2);
  ap::Planner with(grid, {ap::Method::fast, true, 0.0, 8}), without(grid, {ap::Method::fast, true, 0.0, 0});
  with.warm_up();
  without.warm_up();
  EXPECT_EQ(with.stats().landmarks, 0);
  for (int q = 0; q < 100; ++q) {
    const ap::Vec2 a(std::floor(unit(rng) * 150) + 0.5, std::floor(unit(rng) * 150) + 0.5), b(std::floor(unit(rng) * 150) + 0.5, std::floor(unit(rng) * 150) + 0.5);
    const ap::PlanResult x = with.plan(a, b), y = without.plan(a, b);
    ASSERT_EQ(x.status, y.status);
    EXPECT_EQ(x.expanded, y.expanded) << "query " << q;
  }
}

TEST(FastPlanner, AWarmUpLeavesTheReachOutOnOpenGroundOnly) {
  // On open random ground the reach bounds a few edges in a hundred and few
  // edges end in a dead end: the warm-up leaves both out, and the sight
  // boxes alone spare the tests of the segment to D. Rooms keep them.
  // Either way the lengths are a cold planner's.
  std::uniform_real_distribution<double> unit(0, 1);
  auto same_lengths = [&](const ap::Grid& grid, std::mt19937_64& rng) {
    ap::Planner warm(grid), cold(grid);
    warm.warm_up();
    const int n = grid.width();
    for (int q = 0; q < 200; ++q) {
      const ap::Vec2 a(std::floor(unit(rng) * n) + 0.5, std::floor(unit(rng) * n) + 0.5), b(std::floor(unit(rng) * n) + 0.5, std::floor(unit(rng) * n) + 0.5);
      const ap::PlanResult x = warm.plan(a, b), y = cold.plan(a, b);
      EXPECT_EQ(x.status, y.status) << "query " << q;
      if (x.found() && y.found()) {
        EXPECT_NEAR(x.length, y.length, 1e-9) << "query " << q;
      }
    }
    return warm.stats();
  };
  std::mt19937_64 rng(52);
  const ap::PlannerStats open = same_lengths(reference::random_grid(rng, 200, 200, 0.1), rng);
  EXPECT_FALSE(open.reach);
  EXPECT_EQ(open.landmarks, 0);
  EXPECT_EQ(open.lists, open.nodes);
  const ap::PlannerStats rooms = same_lengths(rooms_grid(rng, 10, 16, 0.08), rng);
  EXPECT_TRUE(rooms.reach);
  EXPECT_EQ(rooms.landmarks, 8);
}

TEST(FastPlanner, AWarmedUpPlannerOnOpenGroundAnswersAsARebuildAfterChanges) {
  // There the warm-up scans each corner's upper half-plane only and takes
  // the lower half's edges from the corners below; what a corner sees below
  // it stays unknown until a change below it has its lower half scanned.
  // Walls that come and go must still give a fresh planner's lengths (with
  // the lists kept whose upper scan missed a wall below, this fails).
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> unit(0, 1);
  for (bool squeeze : {true, false}) {
    ap::Grid grid = reference::random_grid(rng, 120, 120, 0.1);
    ap::Planner warm(grid, {ap::Method::fast, squeeze});
    warm.warm_up();
    ASSERT_FALSE(warm.stats().reach);  // open ground
    // Walls 12 cells long, across the map's many long sight lines.
    std::uniform_int_distribution<int> cell(0, 107);
    int compared = 0;
    for (int round = 0; round < 20; ++round) {
      std::vector<ap::CellChange> changes;
      const int x = cell(rng), y = cell(rng);
      for (int d = 0; d < 12; ++d) changes.push_back({round % 2 ? ap::Cell{x + d, y} : ap::Cell{x, y + d}, round % 4 != 3, 1e9});
      warm.update(changes);
      for (const auto& c : changes) grid.set(c.cell.x, c.cell.y, c.blocked, c.height_m);
      ap::Planner fresh(grid, {ap::Method::fast, squeeze});
      for (int q = 0; q < 40; ++q) {
        const ap::Vec2 a(std::floor(unit(rng) * 120) + 0.5, std::floor(unit(rng) * 120) + 0.5), b(std::floor(unit(rng) * 120) + 0.5, std::floor(unit(rng) * 120) + 0.5);
        const ap::PlanResult got = warm.plan(a, b), want = fresh.plan(a, b);
        ASSERT_EQ(got.status, want.status) << "round " << round;
        if (!want.found()) continue;
        ASSERT_NEAR(got.length, want.length, 1e-9) << "round " << round << " query " << q << (squeeze ? " squeeze" : " no squeeze");
        ++compared;
      }
    }
    EXPECT_GT(compared, 200);
  }
}

TEST(FastPlanner, AWarmUpAfterEveryListWasDroppedAnswersAsAFreshPlanner) {
  // A warm-up before any query gives each node the list slot of its rank,
  // and its searches then find lists by rank. A warm-up after a change
  // that dropped every list takes the freed slots in another order: its
  // searches must use the list index.
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> unit(0, 1);
  for (bool squeeze : {true, false}) {
    ap::Grid grid = reference::random_grid(rng, 40, 30, 0.15);
    ap::Planner warm(grid, {ap::Method::fast, squeeze});
    warm.warm_up();
    // Two corner cells: a change whose box spans the map, so every list goes.
    const std::vector<ap::CellChange> changes{{{0, 0}, !grid.blocked(0, 0), 1e9}, {{39, 29}, !grid.blocked(39, 29), 1e9}};
    warm.update(changes);
    for (const auto& c : changes) grid.set(c.cell.x, c.cell.y, c.blocked, c.height_m);
    ASSERT_EQ(warm.stats().lists, 0u);
    warm.warm_up();
    ASSERT_EQ(warm.stats().lists, warm.stats().nodes);
    ap::Planner fresh(grid, {ap::Method::fast, squeeze});
    int compared = 0;
    for (int q = 0; q < 200; ++q) {
      const ap::Vec2 a(unit(rng) * 40, unit(rng) * 30), b(std::floor(unit(rng) * 41), std::floor(unit(rng) * 31));
      const ap::PlanResult got = warm.plan(a, b), want = fresh.plan(a, b);
      ASSERT_EQ(got.status, want.status) << "query " << q;
      if (!want.found()) continue;
      ASSERT_NEAR(got.length, want.length, 1e-9) << "query " << q << (squeeze ? " squeeze" : " no squeeze");
      ++compared;
    }
    EXPECT_GT(compared, 100);
  }
}

TEST(FastPlanner, AChangeOnOpenGroundKeepsTheListsOfCornersThatDoNotSeeIt) {
  // A warmed-up list on open ground has no box below its corner until a
  // change below it scans its lower half. A cell blocked near the bottom of
  // a tall map is seen from few corners: the others keep their lists (when
  // a change dropped every list above it, none stayed), and the answers
  // are still a fresh planner's.
  std::mt19937_64 rng(57);
  ap::Grid grid = reference::random_grid(rng, 60, 240, 0.2);
  grid.set(30, 2, false);
  ap::Planner warm(grid, {ap::Method::fast, false});
  warm.warm_up();
  ASSERT_FALSE(warm.stats().reach);  // open ground
  const std::size_t before = warm.stats().lists;
  const std::vector<ap::CellChange> change{{{30, 2}, true, 1e9}};
  warm.update(change);
  grid.set(30, 2, true);
  EXPECT_GT(warm.stats().lists * 10, before * 9) << warm.stats().lists << " of " << before << " lists kept";
  ap::Planner fresh(grid, {ap::Method::fast, false});
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (int q = 0; q < 60; ++q) {
    const ap::Vec2 a(std::floor(unit(rng) * 60) + 0.5, std::floor(unit(rng) * 20) + 0.5), b(std::floor(unit(rng) * 60) + 0.5, std::floor(unit(rng) * 240) + 0.5);
    const ap::PlanResult got = warm.plan(a, b), want = fresh.plan(a, b);
    ASSERT_EQ(got.status, want.status);
    if (!want.found()) continue;
    ASSERT_NEAR(got.length, want.length, 1e-9) << "query " << q;
    ++compared;
  }
  EXPECT_GT(compared, 30);
}

TEST(FastPlanner, LandmarksLieInTheLargestPieceOfAMapCutIntoPockets) {
  // A random 35 % map without the squeeze winds (detours of some 30 %) and
  // falls apart into pieces. Here a wall along row 3 also cuts off a strip
  // of rows 0-2, which holds the map's first corners. Landmarks there would
  // bound nothing elsewhere; in the largest piece they spare a good share of
  // its expansions.
  std::mt19937_64 rng(51);
  ap::Grid grid = reference::random_grid(rng, 150, 150, 0.35);
  for (int x = 0; x < 150; ++x) {
    for (int y = 0; y < 3; ++y) grid.set(x, y, y == 1 && x % 10 == 5);
    grid.set(x, 3, true);
  }
  const LandmarkComparison c = compare_landmarks(grid, false, rng, 400, 4);
  EXPECT_GT(c.found, 50);
  EXPECT_LT(c.expanded_with * 10, c.expanded_without * 8) << c.expanded_with << " against " << c.expanded_without;
}

TEST(FastPlanner, AChangeVoidsTheLandmarks) {
  // Landmark distances from before a door closed would overstate what is
  // left to fly through the other doors' detours... or understate them: a
  // bound from stale distances is no bound. After the change the planner
  // must give a fresh planner's lengths.
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> unit(0, 1);
  ap::Grid grid = rooms_grid(rng, 5, 25, 0.0);
  const int n = grid.width();
  ap::Planner warm(grid);
  warm.warm_up();
  // Close every door of the wall x = 50 but the top one.
  std::vector<ap::CellChange> closed;
  for (int y = 1; y < 100; ++y)
    if (!grid.blocked(50, y)) closed.push_back({{50, y}, true});
  ASSERT_FALSE(closed.empty());
  ASSERT_EQ(warm.stats().landmarks, 8);
  warm.update(closed);
  EXPECT_EQ(warm.stats().landmarks, 0);
  for (const auto& c : closed) grid.set(c.cell.x, c.cell.y, true);
  ap::Planner fresh(grid);
  for (int q = 0; q < 200; ++q) {
    const ap::Vec2 a(std::floor(unit(rng) * 50) + 0.5, std::floor(unit(rng) * 100) + 0.5), b(50 + std::floor(unit(rng) * (n - 50)) + 0.5, std::floor(unit(rng) * 100) + 0.5);
    const ap::PlanResult x = warm.plan(a, b), y = fresh.plan(a, b);
    ASSERT_EQ(x.status, y.status) << "query " << q;
    if (x.found()) {
      ASSERT_NEAR(x.length, y.length, 1e-9) << "query " << q;
    }
  }
}

TEST(FastPlanner, AColdPlannerStopsCachingOnOpenGroundOnly) {
  // On open ground (a random 10 % map: a corner sees some 40 others) a list
  // costs more than the narrow wedges a corner's later expansions look at:
  // once the cold reach has turned itself off, corners without a list stay
  // without. Rooms keep caching, and so does a denser random map (its lists
  // are short: about 19 edges on random512-20-0).
  std::uniform_real_distribution<double> unit(0, 1);
  auto fly = [&](ap::Planner& cold, ap::Planner& warm, std::mt19937_64& rng, int queries) {
    const int n = cold.grid().width();
    for (int q = 0; q < queries; ++q) {
      const ap::Vec2 a(std::floor(unit(rng) * n) + 0.5, std::floor(unit(rng) * n) + 0.5), b(std::floor(unit(rng) * n) + 0.5, std::floor(unit(rng) * n) + 0.5);
      const ap::PlanResult x = cold.plan(a, b), y = warm.plan(a, b);
      ASSERT_EQ(x.status, y.status) << "query " << q;
      if (x.found()) {
        ASSERT_NEAR(x.length, y.length, 1e-9) << "query " << q;
      }
    }
  };
  {
    std::mt19937_64 rng(48);
    const ap::Grid grid = reference::random_grid(rng, 200, 200, 0.1);
    ap::Planner cold(grid), warm(grid);
    warm.warm_up();
    fly(cold, warm, rng, 300);
    const ap::PlannerStats st = cold.stats();
    EXPECT_FALSE(st.caching);
    EXPECT_FALSE(st.reach);
    EXPECT_GE(st.edges, 30 * st.lists);
    // From here on no list is added, and lengths stay exact.
    fly(cold, warm, rng, 200);
    EXPECT_EQ(cold.stats().lists, st.lists);
    EXPECT_LT(st.lists * 4, st.nodes);
    EXPECT_TRUE(warm.stats().caching);  // a warm planner has every list anyway
    EXPECT_EQ(warm.stats().lists, warm.stats().nodes);
  }
  {
    std::mt19937_64 rng(49);
    const ap::Grid grid = reference::random_grid(rng, 200, 200, 0.2);
    ap::Planner cold(grid), warm(grid);
    warm.warm_up();
    fly(cold, warm, rng, 500);
    EXPECT_TRUE(cold.stats().caching) << cold.stats().edges << " edges in " << cold.stats().lists << " lists";
  }
  {
    std::mt19937_64 rng(50);
    const ap::Grid grid = rooms_grid(rng, 10, 16, 0.08);
    ap::Planner cold(grid), warm(grid);
    warm.warm_up();
    fly(cold, warm, rng, 500);
    EXPECT_TRUE(cold.stats().caching);
    EXPECT_LT(cold.stats().edges, 30 * cold.stats().lists);
  }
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
