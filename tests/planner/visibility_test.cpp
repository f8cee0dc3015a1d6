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

std::string ascii(const ap::Grid& g) {
  std::string s;
  for (int y = g.height() - 1; y >= 0; --y) {
    for (int x = 0; x < g.width(); ++x) s += g.blocked(x, y) ? '#' : '.';
    s += '\n';
  }
  return s;
}

// Every corner reported by the cones from a root (and by the walks along its
// lattice line), in all strips the cones reach.
std::set<std::pair<int, int>> reported_corners(const dt::Occupancy& occ, dt::Pt r) {
  std::set<std::pair<int, int>> out;
  auto corner = [&](int X, int Y) { out.insert({X, Y}); };
  for (int dir : {+1, -1}) {
    std::vector<dt::Cone> cones{dt::Cone{}}, next;
    for (int j = dt::first_strip(r, dir); !cones.empty() && j >= 0 && j < occ.height(); j += dir) {
      next.clear();
      for (const dt::Cone& c : cones)
        if (dt::cross_strip(occ, r, dir, j, c, corner, next)) next.push_back(c);
      std::swap(cones, next);
    }
    if (r.y == std::floor(r.y)) dt::walk_line(occ, r, dir, corner);
  }
  return out;
}

TEST(Visibility, ConesReportEveryCornerAPathCanBendAtAndOnlyVisibleOnes) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> unit(0, 1);
  int bends = 0;
  for (int m = 0; m < 300; ++m) {
    const int w = 1 + int(14 * unit(rng)), h = 1 + int(14 * unit(rng));
    const ap::Grid g = reference::random_grid(rng, w, h, 0.45);
    const auto ref = reference::Map::from(g);
    for (bool squeeze : {true, false}) {
      const dt::Occupancy occ(g, squeeze);
      for (int q = 0; q < 4; ++q) {
        const ap::Vec2 root = q < 2 ? ap::Vec2(std::floor(unit(rng) * (w + 1)), std::floor(unit(rng) * (h + 1)))
                                    : ap::Vec2(std::floor(unit(rng) * w) + 0.5, std::floor(unit(rng) * h) + 0.5);
        if (!reference::point_free(ref, root, squeeze)) continue;
        const auto seen = reported_corners(occ, {root.x(), root.y()});
        for (int Y = 0; Y <= h; ++Y)
          for (int X = 0; X <= w; ++X) {
            if (X == root.x() && Y == root.y()) continue;
            const bool visible = reference::segment_free(ref, root, ap::Vec2(X, Y), squeeze);
            const bool reported = seen.count({X, Y}) == 1;
            ASSERT_TRUE(visible || !reported) << "map " << m << " root (" << root.x() << "," << root.y() << ") reported hidden (" << X << "," << Y << ") squeeze " << squeeze << "\n" << ascii(g);
            // A bend corner: one obstacle cell (or, with the squeeze, two touching
            // diagonally) that the ray from the root does not run into.
            const std::uint8_t mask = occ.quad_mask(X, Y);
            const bool convex = mask == dt::kQ0 || mask == dt::kQ1 || mask == dt::kQ2 || mask == dt::kQ3;
            if (!(convex || (squeeze && occ.is_pinch(X, Y)))) continue;
            const double p = (X - root.x()) * (Y - root.y());
            const bool tangent = !((mask & (dt::kQ0 | dt::kQ2)) && p > 0) && !((mask & (dt::kQ1 | dt::kQ3)) && p < 0);
            if (!(visible && tangent)) continue;
            ++bends;
            ASSERT_TRUE(reported) << "map " << m << " root (" << root.x() << "," << root.y() << ") missed corner (" << X << ","
                                  << Y << ") squeeze " << squeeze;
          }
      }
    }
  }
  EXPECT_GT(bends, 5000);
}

// Runs check("as built"), sets `changes` random cells of rows 0 .. rows - 1
// of g to random values, refreshes occ on them and runs check("after a
// change").
template <class Check>
void check_before_and_after_a_change(ap::Grid& g, dt::Occupancy& occ, std::mt19937_64& rng, int rows, int changes, Check check) {
  check("as built");
  for (int k = 0; k < changes; ++k) g.set(static_cast<int>(rng() % static_cast<unsigned>(g.width())), static_cast<int>(rng() % static_cast<unsigned>(rows)), rng() % 2 == 0);
  occ.refresh(g, 0, rows - 1);
  check("after a change");
}

TEST(Visibility, EightZeroOrOneBytesBecomeEightBits) {
  for (unsigned pattern = 0; pattern < 256; ++pattern) {
    std::uint64_t eight = 0;
    for (int i = 0; i < 8; ++i) eight |= std::uint64_t{(pattern >> i) & 1u} << (8 * i);
    EXPECT_EQ(ap::detail::bytes01_to_bits(eight), pattern) << "pattern " << pattern;
  }
}

TEST(Visibility, RunsAreEveryRowsMaximalFreeStretchesBuiltAndRefreshed) {
  // A map built writes its runs in one pass, a refresh rewrites rows in
  // place: either way a row's runs are its maximal stretches of free cells,
  // left to right, [begin, end) in cell x, and every row's start in the
  // flat array follows the one before (the rows after a refresh shift).
  std::mt19937_64 rng(21);
  auto stretches = [](const ap::Grid& g, int y) {
    std::vector<std::pair<int, int>> out;
    for (int x = 0; x < g.width();) {
      if (g.blocked(x, y)) {
        ++x;
        continue;
      }
      const int begin = x;
      while (x < g.width() && !g.blocked(x, y)) ++x;
      out.emplace_back(begin, x);
    }
    return out;
  };
  for (auto [w, h] : {std::pair{1, 1}, std::pair{7, 3}, std::pair{80, 80}, std::pair{301, 40}}) {
    for (double density : {0.0, 0.1, 0.5, 1.0}) {
      ap::Grid g = reference::random_grid(rng, w, h, density);
      for (bool squeeze : {false, true}) {
        dt::Occupancy occ(g, squeeze);
        check_before_and_after_a_change(g, occ, rng, std::min(h, 5), 3 * w, [&](const char* when) {
          for (int y = 0; y < h; ++y) {
            const auto runs = occ.runs(y);
            std::vector<std::pair<int, int>> got;
            for (const dt::Run& r : runs) got.emplace_back(r.begin, r.end);
            ASSERT_EQ(got, stretches(g, y)) << w << " x " << h << " at " << density << ", " << when << ", row " << y;
          }
        });
      }
    }
  }
}

TEST(Visibility, LineEndMatchesACellByCellWalk) {
  // How far one flies along a lattice line, by the rows' free bits: as a
  // walk cell by cell finds it (a piece passable while a cell beside it is
  // free; without the squeeze a pinch point ends it), from every lattice
  // point of lines at the map's edges and inside it, both ways, with and
  // without the squeeze, also after cells change.
  std::mt19937_64 rng(12);
  for (auto [w, h] : {std::pair{70, 9}, std::pair{300, 12}}) {
    for (double density : {0.05, 0.4}) {
      ap::Grid g = reference::random_grid(rng, w, h, density);
      for (bool squeeze : {false, true}) {
        dt::Occupancy occ(g, squeeze);
        auto walk = [&](int X, int Y, int dir) {
          int end = X;
          for (int c = dir > 0 ? X : X - 1; c >= 0 && c < w && !(occ.blocked(c, Y - 1) && occ.blocked(c, Y)); c += dir) {
            end = dir > 0 ? c + 1 : c;
            if (!squeeze && occ.is_pinch(end, Y)) break;
          }
          return end;
        };
        auto check = [&](const char* when) {
          std::size_t far = 0;
          for (int Y = 0; Y <= h; ++Y) {
            for (int X = 0; X <= w; ++X) {
              for (int dir : {+1, -1}) {
                const int want = walk(X, Y, dir);
                far += std::abs(want - X) > 64;
                ASSERT_EQ(occ.line_end(X, Y, dir), want) << w << " x " << h << " at " << density << (squeeze ? " squeeze " : " ") << when
                                                         << ", from (" << X << ", " << Y << ") dir " << dir;
              }
            }
          }
          if (density < 0.1) {
            EXPECT_GT(far, 0u) << when;  // flights across words
          }
        };
        check_before_and_after_a_change(g, occ, rng, 4, 60, check);
      }
    }
  }
}

TEST(Visibility, AnyPinchMatchesThePinchList) {
  // The pinch bits answer whether a pinch lies in [x0, x1] on a line: as the
  // sorted list says, for ranges that start and end anywhere (inside a word,
  // across words, past the line's ends), also after cells change.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  for (auto [w, h] : {std::pair{63, 40}, std::pair{200, 150}}) {
    ap::Grid g = reference::random_grid(rng, w, h, 0.35);
    dt::Occupancy occ(g, false);
    auto check = [&](const char* when) {
      std::size_t hits = 0;
      for (int q = 0; q < 20000; ++q) {
        const int Y = static_cast<int>(unit(rng) * (h + 1));
        auto at = [&] { return unit(rng) < 0.3 ? std::floor(unit(rng) * (w + 5)) - 2 : unit(rng) * (w + 4) - 2; };
        double x0 = at(), x1 = unit(rng) < 0.5 ? x0 + unit(rng) * 6 : at();
        bool want = false;
        for (int px : occ.pinches_on_line(Y)) want |= x0 <= px && px <= x1;
        hits += want;
        ASSERT_EQ(occ.any_pinch(Y, x0, x1), want) << w << " x " << h << " " << when << ", line " << Y << ", x " << x0 << " .. " << x1;
      }
      EXPECT_GT(hits, 2000u) << when;  // the ranges do hold pinches
    };
    check_before_and_after_a_change(g, occ, rng, 20, 500, check);
  }
}

TEST(Visibility, FirstRunEndingFromMatchesItsDefinition) {
  // Maps of up to 512 x 512 answer from a table of run counts, larger ones
  // by a binary search: both must give the first run whose end is >= x, also
  // after cells change (the table is rebuilt per row).
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0, 1);
  for (auto [w, h] : {std::pair{300, 300}, std::pair{700, 500}}) {
    ap::Grid g = reference::random_grid(rng, w, h, 0.3);
    dt::Occupancy occ(g, true);
    auto check = [&](const char* when) {
      for (int q = 0; q < 20000; ++q) {
        const int row = static_cast<int>(unit(rng) * h);
        const double x = unit(rng) < 0.5 ? std::floor(unit(rng) * (w + 3)) - 1 : unit(rng) * (w + 2) - 1;
        const auto runs = occ.runs(row);
        std::size_t want = 0;
        while (want < runs.size() && runs[want].end < x) ++want;
        ASSERT_EQ(occ.first_run_ending_from(row, x), want) << w << " x " << h << " " << when << ", row " << row << ", x " << x;
      }
    };
    check("as built");
    for (int k = 0; k < 2000; ++k) g.set(static_cast<int>(unit(rng) * w), static_cast<int>(unit(rng) * 40), unit(rng) < 0.5);
    occ.refresh(g, 0, 39);
    check("after a change");
  }
}
