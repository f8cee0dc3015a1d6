#pragma once
// SVG drawings in the style of the paper's figures: shaded obstacle cells, the
// path in red, deflection points as blue circles, S and D marked.
#include "autodrone/planner/grid.hpp"

#include <string>
#include <vector>

namespace autodrone::planner {

struct SvgPath {
  std::vector<Vec2> waypoints;  ///< metres
  std::string color = "#d62728";
};

struct SvgDef {
  double max_pixels = 900;   ///< longest side of the image in pixels
  bool grid_lines = true;    ///< cell borders (drawn only when cells are >= 4 px)
  std::string title;         ///< caption under the map (optional)
};

/// The map and paths as a standalone SVG document.
std::string render_svg(const Grid& grid, const std::vector<SvgPath>& paths, const SvgDef& def = {});

}  // namespace autodrone::planner
