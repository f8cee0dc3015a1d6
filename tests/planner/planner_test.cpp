// Property tests of the planner facade against the brute-force reference, the
// paper's worked example, endpoint errors, clearance and incremental updates.
#include "autodrone/planner/planner.hpp"
#include "failing_new.hpp"
#include "reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

namespace ap = autodrone::planner;

namespace {

using reference::random_grid;

ap::Vec2 random_point(std::mt19937_64& rng, int w, int h) {
  std::uniform_int_distribution<int> kind(0, 2), X(0, w), Y(0, h);
  switch (kind(rng)) {
    case 0: return {double(X(rng)), double(Y(rng))};  // a corner
    case 1: return {std::min(w - 1, X(rng)) + 0.5, std::min(h - 1, Y(rng)) + 0.5};  // a cell centre
    default: {
      std::uniform_real_distribution<double> ux(0, w), uy(0, h);
      return {ux(rng), uy(rng)};  // anywhere
    }
  }
}

struct Counts {
  int found = 0, unreachable = 0, invalid = 0;
};

// Every query: same status as the reference, same length to 1e-9, a path the
// reference's exact checker accepts, starting at S and ending at D.
void check_against_reference(std::uint64_t seed, int maps, int max_side, Counts& counts) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int m = 0; m < maps; ++m) {
    const int w = 1 + int(max_side * unit(rng) * unit(rng)), h = 1 + int(max_side * unit(rng) * unit(rng));
    const double density = 0.6 * unit(rng);
    const ap::Grid grid = random_grid(rng, std::min(w, max_side), std::min(h, max_side), density);
    const reference::Map rmap = reference::Map::from(grid);
    for (bool squeeze : {true, false}) {
      const reference::Graph ref(rmap, squeeze);
      ap::Planner fast(grid, {ap::Method::fast, squeeze, 0.0});
      ap::Planner paper(grid, {ap::Method::paper, squeeze, 0.0});
      // Every corner's tangent edges cached: the search that serves a map's
      // later queries (edges in each wedge, the exact taut test only at its bounds).
      ap::Planner warm(grid, {ap::Method::fast, squeeze, 0.0});
      warm.warm_up();
      for (int q = 0; q < 6; ++q) {
        const ap::Vec2 s = random_point(rng, grid.width(), grid.height()), d = random_point(rng, grid.width(), grid.height());
        const double want = ref.shortest(s, d);
        for (ap::Planner* planner : {&fast, &paper, &warm}) {
          const ap::PlanResult r = planner->plan(s, d);
          SCOPED_TRACE(testing::Message() << "seed " << seed << " map " << m << " " << grid.width() << "x" << grid.height()
                                          << " squeeze " << squeeze << " method " << ap::to_string(planner->def().method)
                                          << (planner == &warm ? " (warmed up)" : "")
                                          << " s (" << s.x() << "," << s.y() << ") d (" << d.x() << "," << d.y() << ")");
          if (want == -2) {
            ASSERT_EQ(r.status, ap::Status::invalid_endpoint);
            ASSERT_FALSE(r.reason.empty());
            if (planner == &fast) ++counts.invalid;
            continue;
          }
          if (want == -1) {
            ASSERT_EQ(r.status, ap::Status::unreachable);
            if (planner == &fast) ++counts.unreachable;
            continue;
          }
          ASSERT_EQ(r.status, ap::Status::found) << r.reason;
          ASSERT_NEAR(r.length, want, 1e-9);
          ASSERT_GE(r.waypoints.size(), 2u);
          ASSERT_EQ(r.waypoints.front(), s);
          ASSERT_EQ(r.waypoints.back(), d);
          ASSERT_EQ(r.headings_deg.size(), r.waypoints.size() - 1);
          for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
            ASSERT_TRUE(reference::segment_free(rmap, r.waypoints[i], r.waypoints[i + 1], squeeze)) << "leg " << i;
          if (planner == &fast) ++counts.found;
        }
      }
    }
  }
}

}  // namespace

TEST(PlannerProperty, SmallMapsMatchBruteForce) {
  Counts c;
  check_against_reference(1, 2500, 12, c);
  // The sample must exercise every outcome, or the test proves little.
  EXPECT_GT(c.found, 5000);
  EXPECT_GT(c.unreachable, 200);
  EXPECT_GT(c.invalid, 500);
}

TEST(PlannerProperty, LargerMapsMatchBruteForce) {
  Counts c;
  check_against_reference(2, 120, 30, c);
  EXPECT_GT(c.found, 300);
}

TEST(PlannerProperty, ClearancePathsKeepTheirDistance) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  int checked = 0;
  for (int m = 0; m < 300; ++m) {
    const int w = 4 + int(26 * unit(rng)), h = 4 + int(26 * unit(rng));
    const ap::Grid grid = random_grid(rng, w, h, 0.25 * unit(rng));
    for (double r : {0.3, 0.7, 1.5}) {
      ap::Planner planner(grid, {ap::Method::fast, true, r});
      for (int q = 0; q < 3; ++q) {
      const ap::Vec2 s = random_point(rng, w, h), d = random_point(rng, w, h);
      const ap::PlanResult res = planner.plan(s, d);
      if (!res.found()) continue;
      ++checked;
      for (std::size_t i = 0; i + 1 < res.waypoints.size(); ++i)
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            if (grid.blocked(x, y)) {
              ASSERT_GE(reference::segment_cell_distance(res.waypoints[i], res.waypoints[i + 1], x, y), r - 1e-9)
                  << "map " << m << " r " << r << " leg " << i << " cell " << x << "," << y;
            }
      }
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(PlannerPaperExample, SixByFourCellsOfThreeUnits) {
  // The paper's Fig. 3(a) arithmetic on a layout of our own: 6 x 4 cells of 3
  // units, 5 obstacle cells, optimum (0,0) -> (9,9) -> (18,12).
  const ap::Grid grid = ap::Grid::parse_ascii(
      "#.....\n"
      "...#..\n"
      "...#..\n"
      "...#.#\n",
      "fig3a", 3.0);
  ASSERT_EQ(grid.blocked_count(), 5u);
  for (ap::Method m : {ap::Method::paper, ap::Method::fast}) {
    ap::Planner planner(grid, {m});
    const ap::PlanResult r = planner.plan({0, 0}, {18, 12});
    ASSERT_TRUE(r.found());
    EXPECT_NEAR(r.length, std::sqrt(162.0) + std::sqrt(90.0), 1e-12);
    EXPECT_NEAR(r.length, 22.2148, 1e-4);
    ASSERT_EQ(r.waypoints.size(), 3u);
    EXPECT_EQ(r.waypoints[1], ap::Vec2(9, 9));
    EXPECT_NEAR(r.headings_deg[0], 45.0, 1e-12);
    EXPECT_NEAR(r.headings_deg[1], std::atan2(1.0, 3.0) * 180 / M_PI, 1e-12);
  }
}

TEST(PlannerSemantics, SqueezeThroughDiagonalTouchOnlyWhenAllowed) {
  // Two blocked cells touching at (1,1); the only way from lower-right to
  // upper-left through the middle is the pinch.
  const ap::Grid grid = ap::Grid::parse_ascii(
      "#.#\n"
      ".#.\n"
      "#.#\n", "pinch");
  ap::Planner squeeze(grid, {ap::Method::fast, true});
  ap::PlanResult r = squeeze.plan({0, 1.5}, {1.5, 3});
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.waypoints.size(), 3u);
  EXPECT_EQ(r.waypoints[1], ap::Vec2(1, 2));
  ap::Planner strict(grid, {ap::Method::fast, false});
  EXPECT_EQ(strict.plan({0, 1.5}, {1.5, 3}).status, ap::Status::unreachable);
  ap::Planner strict_paper(grid, {ap::Method::paper, false});
  EXPECT_EQ(strict_paper.plan({0, 1.5}, {1.5, 3}).status, ap::Status::unreachable);
  EXPECT_EQ(strict.plan({1, 2}, {1.5, 3}).status, ap::Status::invalid_endpoint);
}

TEST(PlannerSemantics, NeverAlongAnEdgeSharedByTwoObstacleCells) {
  // A wall of two cells stacked vertically: x = 1 between them is blocked, so
  // the path goes around the wall's end instead of along the shared edge.
  const ap::Grid grid = ap::Grid::parse_ascii(
      "...\n"
      "##.\n"
      "...\n", "wall");
  ap::Planner planner(grid);
  const ap::PlanResult r = planner.plan({0, 1}, {2, 1});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.length, 2.0, 1e-12);  // along the wall's free bottom edge
  const ap::PlanResult blocked = planner.plan({1, 0.5}, {1, 2.5});
  ASSERT_TRUE(blocked.found());
  EXPECT_GT(blocked.length, 2.0 + 1e-9);  // cannot cross x in [0, 2] at y = 1..2 straight
}

TEST(PlannerSemantics, MapBorderOnlyBesideAFreeCell) {
  const ap::Grid grid = ap::Grid::parse_ascii(".#.\n...\n", "border");
  ap::Planner planner(grid);
  const ap::PlanResult r = planner.plan({0, 2}, {3, 2});  // along the top border, blocked in the middle
  ASSERT_TRUE(r.found());
  EXPECT_GT(r.length, 3.0 + 1e-9);
}

TEST(PlannerErrors, EndpointsOutsideOrInsideObstaclesHaveReasons) {
  const ap::Grid grid = ap::Grid::parse_ascii("...\n.#.\n...\n", "e");
  ap::Planner planner(grid);
  ap::PlanResult r = planner.plan({1.5, 1.5}, {0, 0});
  EXPECT_EQ(r.status, ap::Status::invalid_endpoint);
  EXPECT_EQ(r.bad_endpoint, ap::Endpoint::start);
  EXPECT_NE(r.reason.find("inside an obstacle"), std::string::npos) << r.reason;
  r = planner.plan({0, 0}, {3.5, 0});
  EXPECT_EQ(r.status, ap::Status::invalid_endpoint);
  EXPECT_EQ(r.bad_endpoint, ap::Endpoint::destination);
  EXPECT_NE(r.reason.find("outside the map"), std::string::npos) << r.reason;
  EXPECT_EQ(planner.plan({0, 0}, {2.5, 2.5}).bad_endpoint, ap::Endpoint::none);
  r = planner.plan({0, 0}, {NAN, 0});
  EXPECT_EQ(r.status, ap::Status::invalid_endpoint);
  EXPECT_NE(r.reason.find("not a finite"), std::string::npos) << r.reason;
  ap::Planner clear(grid, {ap::Method::fast, true, 0.4});
  r = clear.plan({1.2, 0.8}, {0, 0});
  EXPECT_EQ(r.status, ap::Status::invalid_endpoint);
  EXPECT_NE(r.reason.find("clearance"), std::string::npos) << r.reason;
  EXPECT_THROW(ap::Planner(grid, {ap::Method::fast, true, -1.0}), ap::MapError);
  // Landmarks: 0 to PlannerDef::kMaxLandmarks, else a MapError that names them.
  for (int k : {-1, ap::PlannerDef::kMaxLandmarks + 1}) {
    try {
      ap::Planner bad(grid, {ap::Method::fast, true, 0.0, k});
      ADD_FAILURE() << k << " landmarks accepted";
    } catch (const ap::MapError& e) {
      EXPECT_NE(std::string(e.what()).find("landmarks"), std::string::npos) << e.what();
    }
  }
  for (int k : {0, ap::PlannerDef::kMaxLandmarks}) EXPECT_NO_THROW(ap::Planner(grid, {ap::Method::fast, true, 0.0, k}));
}

// A thread's first query gets its search scratch then (for a small map, its
// entries mapped in by mmap; else from calloc): when that memory is not
// there, the query answers out_of_memory, and the thread's next query makes
// the scratch and answers as a fresh planner does. Each try on a thread of
// its own, whose scratch is still empty.
TEST(PlannerErrors, AThreadsFirstQueryWithoutMemoryForItsScratchAnswersSo) {
  if (!test_support::counts_calloc_and_mmap()) GTEST_SKIP() << "calloc and mmap are the sanitizer's here";
  std::mt19937_64 rng(32);
  for (const int side : {40, 200}) {  // entries mapped in (40 x 40), and from calloc (200 x 200: more than 256 KB of them)
    const ap::Grid grid = random_grid(rng, side, side, 0.2);
    ap::Vec2 a, b;
    ap::PlanResult want;
    do {  // two points a path joins
      a = random_point(rng, side, side), b = random_point(rng, side, side);
      want = ap::Planner(grid).plan(a, b);
    } while (!want.found() || want.waypoints.size() < 3);
    int failed = 0;
    for (long k = 0;; ++k) {
      ap::PlanResult first, second;
      bool hit = false;
      std::thread([&] {
        ap::Planner p(grid);
        test_support::fail_allocation_after(k);
        first = p.plan(a, b);
        hit = test_support::allocation_failed();
        test_support::fail_allocation_after(-1);
        second = p.plan(a, b);
      }).join();
      const std::string what = std::to_string(side) + " x " + std::to_string(side) + ", failing at allocation " + std::to_string(k);
      ASSERT_EQ(second.length, want.length) << what;
      if (!hit) {
        ASSERT_EQ(first.length, want.length) << what;
        break;
      }
      ++failed;
      ASSERT_EQ(first.status, ap::Status::out_of_memory) << what;
    }
    EXPECT_GE(failed, 1) << side;
  }
}

// A query that runs out of memory anywhere answers out_of_memory and does
// not throw; every later query is answered as a fresh planner answers it
// (the half-made caches dropped: a warmed-up planner is cold again). If the
// map data cannot be built again either, queries answer out_of_memory until
// one can, and the stats are zero meanwhile.
TEST(PlannerErrors, AQueryThatRunsOutOfMemoryAnswersSoThenAsAFreshPlanner) {
  std::mt19937_64 rng(31);
  const int w = 40, h = 30;
  const ap::Grid grid = random_grid(rng, w, h, 0.15);
  std::vector<std::pair<ap::Vec2, ap::Vec2>> queries;
  for (int q = 0; q < 12; ++q) queries.push_back({random_point(rng, w, h), random_point(rng, w, h)});
  const std::size_t failing = 9;  // the query that runs out of memory; those before fill the caches
  struct Case {
    ap::Method method;
    bool warm;
  };
  for (const Case c : {Case{ap::Method::fast, false}, Case{ap::Method::fast, true}, Case{ap::Method::paper, false}}) {
    const ap::PlannerDef def{c.method, true};
    ap::Planner fresh(grid, def);
    std::vector<ap::PlanResult> want;
    for (const auto& [a, b] : queries) want.push_back(fresh.plan(a, b));
    ASSERT_TRUE(want[failing].found());
    auto answers_as_fresh = [&](ap::Planner& p, const std::string& what) {
      for (std::size_t q = 0; q < queries.size(); ++q) {
        const ap::PlanResult r = p.plan(queries[q].first, queries[q].second);
        ASSERT_EQ(r.status, want[q].status) << what << ", query " << q;
        ASSERT_EQ(r.length, want[q].length) << what << ", query " << q;
      }
    };
    int failed = 0;
    for (long k = 0;; k += 1 + k / 8) {
      const std::string what = std::string(ap::to_string(c.method)) + (c.warm ? " warmed up" : "") + ", failing at allocation " + std::to_string(k);
      ap::Planner p(grid, def);
      if (c.warm) p.warm_up();
      for (std::size_t q = 0; q < failing; ++q) p.plan(queries[q].first, queries[q].second);
      test_support::fail_allocation_after(k);
      const ap::PlanResult r = p.plan(queries[failing].first, queries[failing].second);
      test_support::fail_allocation_after(-1);
      if (r.status != ap::Status::out_of_memory) {  // k beyond the query's allocations
        ASSERT_EQ(r.length, want[failing].length) << what;
        break;
      }
      ++failed;
      EXPECT_NE(r.reason.find("out of memory"), std::string::npos) << what << ": " << r.reason;
      EXPECT_TRUE(r.waypoints.empty()) << what;
      EXPECT_EQ(r.length, 0.0) << what;
      const ap::PlannerStats st = p.stats();
      EXPECT_GT(st.nodes, 0u) << what;  // built again at once
      if (c.method == ap::Method::fast) {
        EXPECT_EQ(st.lists, 0u) << what;  // what the warm-up and the queries cached is gone
        EXPECT_EQ(st.landmarks, 0) << what;
      }
      answers_as_fresh(p, what);
      if (HasFatalFailure()) return;
    }
    EXPECT_GE(failed, 3) << ap::to_string(c.method) << (c.warm ? " warmed up" : "");
    // The build after the failure fails too: the map data stays dropped
    // until a call can build it; meanwhile a query answers out_of_memory
    // (its reason may be lost with the memory) and the stats are zero.
    ap::Planner p(grid, def);
    if (c.warm) p.warm_up();
    test_support::fail_allocations_after(0, 1000000);
    const ap::PlanResult r1 = p.plan(queries[failing].first, queries[failing].second);
    const ap::PlanResult r2 = p.plan(queries[failing].first, queries[failing].second);
    test_support::fail_allocation_after(-1);
    EXPECT_EQ(r1.status, ap::Status::out_of_memory);
    EXPECT_EQ(r2.status, ap::Status::out_of_memory);
    EXPECT_EQ(p.stats().nodes, 0u);
    answers_as_fresh(p, std::string(ap::to_string(c.method)) + " after a failed rebuild");
    EXPECT_GT(p.stats().nodes, 0u);
  }
}

TEST(PlannerResult, HeadingsAndDegenerateQuery) {
  EXPECT_DOUBLE_EQ(ap::heading_deg({0, 0}, {1, 0}), 0.0);
  EXPECT_DOUBLE_EQ(ap::heading_deg({0, 0}, {0, 1}), 90.0);
  EXPECT_DOUBLE_EQ(ap::heading_deg({0, 0}, {-1, 0}), 180.0);
  EXPECT_DOUBLE_EQ(ap::heading_deg({0, 0}, {0, -1}), 270.0);
  const ap::Grid grid(4, 4, 2.0);
  ap::Planner planner(grid);
  const ap::PlanResult same = planner.plan({3, 3}, {3, 3});
  EXPECT_TRUE(same.found());
  EXPECT_EQ(same.length, 0.0);
  const ap::PlanResult straight = planner.plan({0, 0}, {8, 8});
  EXPECT_NEAR(straight.length, std::sqrt(128.0), 1e-12);  // metres, cells of 2 m
}

TEST(PlannerBuild, AGridTakenOverPlansAsACopiedOne) {
  std::mt19937_64 rng(5);
  for (double clearance : {0.0, 0.6}) {
    ap::Grid grid = random_grid(rng, 30, 20, 0.25);
    const ap::Grid kept = grid;
    ap::Planner copied(grid, {ap::Method::fast, true, clearance});
    ap::Planner taken(std::move(grid), {ap::Method::fast, true, clearance});
    EXPECT_EQ(taken.grid(), kept);
    std::uniform_real_distribution<double> x(0, 30), y(0, 20);
    for (int k = 0; k < 50; ++k) {
      const ap::Vec2 s(x(rng), y(rng)), d(x(rng), y(rng));
      const ap::PlanResult a = copied.plan(s, d), b = taken.plan(s, d);
      ASSERT_EQ(a.status, b.status);
      EXPECT_EQ(a.length, b.length);
      EXPECT_EQ(a.waypoints, b.waypoints);
    }
  }
}

// A planner never warmed up caches edges and marks dead ends as queries go;
// its answers after changes must still be a fresh planner's.
TEST(PlannerUpdate, AColdPlannerAfterChangesAnswersAsARebuild) {
  std::mt19937_64 rng(12);
  int compared = 0;
  for (int m = 0; m < 12; ++m) {
    const int w = 30 + 2 * m, h = 24 + m;
    const bool squeeze = m % 2 == 0;
    ap::Grid grid = random_grid(rng, w, h, 0.1 + 0.02 * m);
    ap::Planner planner(grid, {ap::Method::fast, squeeze});
    std::uniform_int_distribution<int> cx(0, w - 4), cy(0, h - 4);
    for (int round = 0; round < 25; ++round) {
      std::vector<ap::CellChange> changes;
      const int x = cx(rng), y = cy(rng);
      for (int dy = 0; dy < 3; ++dy)
        for (int dx = 0; dx < 3; ++dx) changes.push_back({{x + dx, y + dy}, round % 2 == 1, 1e9});
      planner.update(changes);
      for (const auto& c : changes) grid.set(c.cell.x, c.cell.y, c.blocked, c.height_m);
      ap::Planner fresh(grid, {ap::Method::fast, squeeze});
      // The nodes are counted afresh around the change (the search's entries
      // are per node, sized by that count).
      ASSERT_EQ(planner.stats().nodes, fresh.stats().nodes) << "map " << m << " round " << round;
      for (int q = 0; q < 20; ++q) {
        const ap::Vec2 s = random_point(rng, w, h), d = random_point(rng, w, h);
        const ap::PlanResult a = planner.plan(s, d), b = fresh.plan(s, d);
        ASSERT_EQ(a.status, b.status) << "map " << m << " round " << round;
        if (!a.found()) continue;
        ASSERT_NEAR(a.length, b.length, 1e-9) << "map " << m << " round " << round;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 3000);
}

TEST(PlannerUpdate, ChangedCellsGiveTheSameAnswersAsARebuild) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> cell(0, 39);
  for (double clearance : {0.0, 0.6}) {
    ap::Grid grid = random_grid(rng, 40, 40, 0.2);
    ap::Planner planner(grid, {ap::Method::fast, true, clearance});
    planner.warm_up();
    for (int round = 0; round < 30; ++round) {
      // A 3x3 obstacle moves by one cell.
      std::vector<ap::CellChange> changes;
      const int x = cell(rng) % 36, y = cell(rng) % 36;
      for (int dy = 0; dy < 3; ++dy)
        for (int dx = 0; dx < 4; ++dx) changes.push_back({{x + dx, y + dy}, dx > 0, 1e9});
      planner.update(changes);
      // Warming up again now and then: the reach boxes are found afresh over
      // lists rebuilt since, in reused slots.
      if (round % 10 == 9) planner.warm_up();
      for (const auto& c : changes) grid.set(c.cell.x, c.cell.y, c.blocked, c.height_m);
      ASSERT_EQ(planner.grid(), grid);
      ASSERT_EQ(planner.search_grid(), grid.inflated(clearance));
      ap::Planner fresh(grid, {ap::Method::fast, true, clearance});
      for (int q = 0; q < 10; ++q) {
        const ap::Vec2 s = random_point(rng, 40, 40), d = random_point(rng, 40, 40);
        const ap::PlanResult a = planner.plan(s, d), b = fresh.plan(s, d);
        ASSERT_EQ(a.status, b.status) << "round " << round;
        if (a.found()) {
          ASSERT_NEAR(a.length, b.length, 1e-9) << "round " << round;
        }
      }
    }
  }
}
