// The MovingAI .map reader: any bytes give a grid or a MapError, never a
// crash, a hang or another exception; a grid it gives has the size it read.
#include "autodrone/planner/grid.hpp"

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const autodrone::planner::Grid g = autodrone::planner::Grid::parse_movingai(text, "fuzz.map");
    autodrone::fuzz::require(g.width() > 0 && g.height() > 0, "a grid with no cells was accepted");
    autodrone::fuzz::require(g.blocked_count() <= static_cast<std::size_t>(g.width()) * static_cast<std::size_t>(g.height()), "more blocked cells than cells");
  } catch (const autodrone::planner::MapError&) {
  }
  return 0;
}
