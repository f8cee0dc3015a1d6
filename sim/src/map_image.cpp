#include "map_image.hpp"

#include <stb/stb_image.h>

#include <algorithm>
#include <climits>
#include <memory>

namespace autodrone::sim {
namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 | static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}

// The PNG's chunk structure, walked without decoding: every chunk must fit in
// the file. stb_image grows its buffer to a chunk's claimed length before it
// reads it (a 132-byte file made it ask for 2 GB: found by fuzz-png_map).
void check_png_chunks(std::span<const std::uint8_t> b, const std::string& source) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 8 || !std::equal(kSignature, kSignature + 8, b.begin()))
    throw planner::MapError(source + ": not a PNG file (the map's image must be a PNG)");
  std::size_t at = 8;
  while (at < b.size()) {
    if (b.size() - at < 12) throw planner::MapError(source + ": the PNG is cut short at byte " + std::to_string(at));
    const std::uint32_t len = be32(&b[at]);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (len > b.size() - at - 12)
      throw planner::MapError(source + ": the PNG's " + type + " chunk at byte " + std::to_string(at) + " claims " + std::to_string(len) +
                              " bytes, more than the file holds");
    at += 12 + len;
    if (type == "IEND") return;
  }
  throw planner::MapError(source + ": the PNG has no IEND chunk (cut short?)");
}

}  // namespace

planner::Grid grid_from_image(std::span<const std::uint8_t> bytes, const std::string& source, double cell_m, double threshold, double height_m) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) throw planner::MapError(source + ": the image file is over 2 GB");
  check_png_chunks(bytes, source);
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
