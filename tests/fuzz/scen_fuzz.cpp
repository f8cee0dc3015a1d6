// The MovingAI .scen reader, both forms: queries or a MapError naming the line.
#include "autodrone/planner/scen.hpp"

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    for (const autodrone::planner::ScenQuery& q : autodrone::planner::parse_scen(text, "fuzz.scen")) {
      autodrone::fuzz::require(q.start.x >= 0 && q.start.x < q.width && q.goal.y >= 0 && q.goal.y < q.height, "a query outside its map was accepted");
      const auto [a, b] = autodrone::planner::scen_endpoints(q, 1.0);
      autodrone::fuzz::require(a.y() > 0 && a.y() < q.height && b.x() > 0 && b.x() < q.width, "an endpoint off its map");
    }
  } catch (const autodrone::planner::MapError& e) {
    autodrone::fuzz::require(std::string_view(e.what()).rfind("fuzz.scen:", 0) == 0, "an error that does not name the file and line");
  }
  return 0;
}
