// The planner on random small maps and endpoints, against its invariants: the
// path is free in the grid, starts at S and ends at D, is no shorter than the
// straight line; both methods agree; a warmed-up planner agrees with a cold one,
// also on the queries that follow on the same cold planner (its caches, and
// the reach it computes from them, filling as they run); and after cells
// change, both updated planners agree with one built afresh on the new map
// (Planner::update keeps the lists a change does not touch).
#include "autodrone/planner/planner.hpp"

#include "fuzz_common.hpp"

#include <cmath>
#include <vector>

namespace ap = autodrone::planner;
using autodrone::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  autodrone::fuzz::Bytes in(data, size);
  // At most 10 x 10 cells: the paper method orders every vertex pair, and a
  // small map keeps the campaign fast; the property tests cover larger ones.
  const int w = in.in(1, 10), h = in.in(1, 10);
  const bool squeeze = in.take<std::uint8_t>() % 2;
  // Densities from open ground (where warm_up() leaves the lists' lower halves
  // unscanned) to cluttered.
  const int percent_blocked = in.in(0, 45);
  ap::Grid g(w, h, 1.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (in.take<std::uint8_t>() % 100 < percent_blocked) g.set(x, y, true);
  // Endpoints on lattice corners, cell centres or anywhere, in and around the map.
  auto point = [&] {
    const int kind = in.take<std::uint8_t>() % 3;
    const double x = in.in(0, 4 * w) / 4.0, y = in.in(0, 4 * h) / 4.0;
    if (kind == 0) return ap::Vec2(std::round(x), std::round(y));
    if (kind == 1) return ap::Vec2(std::floor(x) + 0.5, std::floor(y) + 0.5);
    return ap::Vec2(x + in.take<std::uint8_t>() / 1024.0, y);
  };
  const ap::Vec2 s = point(), d = point();
  ap::Planner fast(g, {ap::Method::fast, squeeze}), paper(g, {ap::Method::paper, squeeze}), warm(g, {ap::Method::fast, squeeze});
  warm.warm_up();
  const ap::PlanResult a = fast.plan(s, d), b = paper.plan(s, d), c = warm.plan(s, d);
  require(a.status == b.status && a.status == c.status, std::string("the methods disagree on the status: ") + ap::to_string(a.status) + ", " +
                                                            ap::to_string(b.status) + ", " + ap::to_string(c.status));
  if (!a.found()) return 0;
  require(std::abs(a.length - b.length) < 1e-9 && std::abs(a.length - c.length) < 1e-9, "the methods disagree on the length");
  require(a.length >= (d - s).norm() - 1e-9, "a path shorter than the straight line");
  require(!a.waypoints.empty() && (a.waypoints.front() - s).norm() < 1e-9 && (a.waypoints.back() - d).norm() < 1e-9, "a path that does not run from S to D");
  std::string why;
  require(ap::path_is_free(g, a.waypoints, squeeze, &why), "a path through an obstacle: " + why);
  require(ap::path_is_free(g, c.waypoints, squeeze, &why), "a warmed-up path through an obstacle: " + why);
  // More queries on the same cold planner, from the rest of the input.
  for (int k = 0; k < 12 && in.left() > 0; ++k) {
    const ap::Vec2 s2 = point(), d2 = point();
    const ap::PlanResult x = fast.plan(s2, d2), y = warm.plan(s2, d2);
    require(x.status == y.status, std::string("a cold planner's later query disagrees on the status: ") + ap::to_string(x.status) + ", " + ap::to_string(y.status));
    if (!x.found()) continue;
    require(std::abs(x.length - y.length) < 1e-9, "a cold planner's later query disagrees on the length");
    require(ap::path_is_free(g, x.waypoints, squeeze, &why), "a cold planner's later path through an obstacle: " + why);
  }
  // Cells change: the warmed-up and the cold planner are updated, a third is
  // built on the new map, and all three must agree.
  if (in.left() == 0) return 0;
  std::vector<ap::CellChange> changes(static_cast<std::size_t>(in.in(1, 4)));
  for (ap::CellChange& change : changes) {
    change.cell = {in.in(0, w - 1), in.in(0, h - 1)};
    change.blocked = !g.blocked(change.cell.x, change.cell.y);
    g.set(change.cell.x, change.cell.y, change.blocked);
  }
  fast.update(changes);
  warm.update(changes);
  ap::Planner fresh(g, {ap::Method::fast, squeeze});
  for (int k = 0; k < 8 && in.left() > 0; ++k) {
    const ap::Vec2 s2 = point(), d2 = point();
    const ap::PlanResult x = fresh.plan(s2, d2), y = fast.plan(s2, d2), z = warm.plan(s2, d2);
    require(x.status == y.status && x.status == z.status, std::string("after a change the planners disagree on the status: fresh ") +
                                                              ap::to_string(x.status) + ", updated cold " + ap::to_string(y.status) +
                                                              ", updated warm " + ap::to_string(z.status));
    if (!x.found()) continue;
    require(std::abs(x.length - y.length) < 1e-9 && std::abs(x.length - z.length) < 1e-9, "after a change the planners disagree on the length");
    require(ap::path_is_free(g, z.waypoints, squeeze, &why), "an updated warm planner's path through an obstacle: " + why);
    require(ap::path_is_free(g, y.waypoints, squeeze, &why), "an updated cold planner's path through an obstacle: " + why);
  }
  return 0;
}
