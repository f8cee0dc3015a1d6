// The scenario loader: any YAML gives a scenario or a ScenarioError (naming
// file, line, column and field), never a crash, a hang or another exception.
// A small scenario it accepts is also built into a World (which may refuse it
// with a ScenarioError naming the file) and stepped.
#include "autodrone/sim/scenario.hpp"
#include "autodrone/sim/world.hpp"

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  autodrone::sim::ScenarioDef def;
  try {
    // Relative map files resolve against a folder with none: those fail as a user's would.
    def = autodrone::sim::parse_scenario(text, "fuzz.yaml", "/nonexistent-fuzz-dir");
  } catch (const autodrone::sim::ScenarioError& e) {
    autodrone::fuzz::require(std::string_view(e.what()).find("fuzz.yaml") != std::string_view::npos, "an error that does not name the file");
    return 0;
  }
  int drones = 0;
  for (const auto& b : def.bases) drones += b.drones;
  const long long cells = static_cast<long long>(def.map.width()) * def.map.height();
  // Big worlds: loading is what is fuzzed; small ones are also built and flown a little.
  if (drones > 6 || cells > 10000 || def.moving.size() > 6 || def.orders.size() > 12) return 0;
  try {
    autodrone::sim::World world(def);
    for (int k = 0; k < 25 && !world.finished(); ++k) world.step();
  } catch (const autodrone::sim::ScenarioError& e) {
    // What only the world can judge (an order stream with no room for its
    // destinations) is refused the same way, naming the file.
    autodrone::fuzz::require(std::string_view(e.what()).find("fuzz.yaml") != std::string_view::npos, "a world error that does not name the file");
  }
  return 0;
}
