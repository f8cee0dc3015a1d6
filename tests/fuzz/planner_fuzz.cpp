// The planner on random small maps and endpoints, against its invariants: the
// path is free in the grid, starts at S and ends at D, is no shorter than the
// straight line; both methods agree; a warmed-up planner agrees with a cold one,
// also on the queries that follow on the same cold planner (its caches, and
// the reach it computes from them, filling as they run).
#include "autodrone/planner/planner.hpp"

#include "fuzz_common.hpp"

#include <cmath>

namespace ap = autodrone::planner;
using autodrone::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  autodrone::fuzz::Bytes in(data, size);
  // At most 10 x 10 cells: the paper method orders every vertex pair, and a
  // small map keeps the campaign fast; the property tests cover larger ones.
  const int w = in.in(1, 10), h = in.in(1, 10);
  const bool squeeze = in.take<std::uint8_t>() % 2;
  ap::Grid g(w, h, 1.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (in.take<std::uint8_t>() % 100 < 35) g.set(x, y, true);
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
  return 0;
}
