// The bird's-eye image reader (scenario `map: {png: ...}`): stb_image on
// arbitrary bytes, behind the size check that refuses images too big to map.
#include "map_image.hpp"

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const autodrone::planner::Grid g = autodrone::sim::grid_from_image({data, size}, "fuzz.png", 1.0, 0.5, 1e9);
    autodrone::fuzz::require(static_cast<long long>(g.width()) * g.height() <= autodrone::sim::kMaxImageCells, "an image over the size limit was read");
  } catch (const autodrone::planner::MapError& e) {
    autodrone::fuzz::require(std::string_view(e.what()).rfind("fuzz.png: ", 0) == 0, "an error that does not name the file");
  }
  return 0;
}
