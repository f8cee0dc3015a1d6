#include "map_image.hpp"

#include <stb/stb_image.h>

#include <climits>
#include <memory>

namespace autodrone::sim {

planner::Grid grid_from_image(std::span<const std::uint8_t> bytes, const std::string& source, double cell_m, double threshold, double height_m) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) throw planner::MapError(source + ": the image file is over 2 GB");
  const int len = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  // Look at the size before decoding: a small file can claim a huge image.
  if (!stbi_info_from_memory(bytes.data(), len, &w, &h, &channels))
    throw planner::MapError(source + ": cannot read the image (" + std::string(stbi_failure_reason()) + ")");
  if (w < 1 || h < 1 || static_cast<long long>(w) * h > kMaxImageCells)
    throw planner::MapError(source + ": the image is " + std::to_string(w) + " x " + std::to_string(h) + " pixels, more than the 8192 x 8192 a map may have");
  const std::unique_ptr<unsigned char, void (*)(void*)> px(stbi_load_from_memory(bytes.data(), len, &w, &h, &channels, 1), stbi_image_free);
  if (!px) throw planner::MapError(source + ": cannot read the image (" + std::string(stbi_failure_reason()) + ")");
  planner::Grid g(w, h, cell_m);
  for (int row = 0; row < h; ++row)
    for (int x = 0; x < w; ++x)
      if (px.get()[static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] < threshold * 255.0)
        g.set(x, h - 1 - row, true, height_m);
  return g;
}

}  // namespace autodrone::sim
