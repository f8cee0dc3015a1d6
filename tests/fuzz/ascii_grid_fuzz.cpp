// The ASCII grid reader (scenario `map: {rows: ...}`, autodrone-plan's .txt maps).
#include "autodrone/planner/grid.hpp"

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const autodrone::planner::Grid g = autodrone::planner::Grid::parse_ascii(text, "fuzz.txt", 2.0);
    autodrone::fuzz::require(g.width() > 0 && g.height() > 0, "a grid with no cells was accepted");
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x)
        autodrone::fuzz::require(g.blocked(x, y) == (g.obstacle_height(x, y) > 0), "a cell's height disagrees with its occupancy");
  } catch (const autodrone::planner::MapError&) {
  }
  return 0;
}
