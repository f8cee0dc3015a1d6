#pragma once
// A bird's-eye image as a map (the scenario's `map: {png: ...}`): one pixel a
// cell, top row first; pixels darker than the threshold are obstacles, as in
// the paper's segmented images. A PNG, its chunk structure checked here, then
// decoded by stb_image from memory.
#include "autodrone/planner/grid.hpp"

#include <cstdint>
#include <span>
#include <string>

namespace autodrone::sim {

/// The largest image read: 8192 x 8192 pixels (67 million cells).
inline constexpr long long kMaxImageCells = 8192LL * 8192LL;

/// The image's grid: cells of cell_m metres, a cell blocked (height_m) where
/// its pixel's grey value is below threshold * 255 (threshold in 0..1).
/// Throws planner::MapError naming `source` for bytes that are not a whole PNG,
/// that stb_image cannot decode, or an image larger than kMaxImageCells.
planner::Grid grid_from_image(std::span<const std::uint8_t> bytes, const std::string& source, double cell_m, double threshold, double height_m);

}  // namespace autodrone::sim
