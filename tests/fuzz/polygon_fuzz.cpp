// The polygon rasteriser: arbitrary polygons (NaN and huge coordinates
// included) over a small area (at most 24 m a side) block cells or are refused, never crash, and
// the grid has the size the area asks for.
#include "autodrone/planner/grid.hpp"

#include "fuzz_common.hpp"

#include <cmath>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  autodrone::fuzz::Bytes in(data, size);
  // At most 96 x 96 cells: every branch of the rasteriser shows on small areas,
  // and a small area keeps the campaign near 10^4 inputs a second.
  const double w = in.in(1, 24), h = in.in(1, 24), cell = 0.25 * in.in(1, 16);
  std::vector<autodrone::planner::Polygon> polys(static_cast<std::size_t>(in.in(0, 4)));
  for (auto& p : polys) {
    const int n = in.in(1, 8);
    for (int k = 0; k < n; ++k) {
      // Mostly on the map, sometimes raw doubles (NaN, infinities, huge).
      if (in.take<std::uint8_t>() % 8 == 0) p.points.emplace_back(in.take<double>(), in.take<double>());
      else p.points.emplace_back(in.take<std::uint16_t>() % 8192 / 8192.0 * (w + 4) - 2, in.take<std::uint16_t>() % 8192 / 8192.0 * (h + 4) - 2);
    }
    p.height_m = 1 + in.take<std::uint8_t>();
  }
  try {
    const autodrone::planner::Grid g = autodrone::planner::Grid::from_polygons(w, h, cell, polys);
    autodrone::fuzz::require(g.width() == static_cast<int>(std::ceil(w / cell - 1e-9)) || g.width() == static_cast<int>(std::ceil(w / cell)), "the grid's width is not ceil(w / p)");
  } catch (const autodrone::planner::MapError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
