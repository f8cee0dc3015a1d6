#pragma once
// MovingAI scenario files (.scen): the benchmark queries beside a .map.
// Both forms are read: "version 1" with tab-separated fields (the current
// sets) and "version 1.0" with fields separated by spaces (the older sets,
// e.g. Baldur's Gate II), with or without a trailing newline, with blank lines
// anywhere. Each query line has nine fields: bucket, map, map width, map
// height, start x, start y, goal x, goal y, optimal length; coordinates count
// cells from the top-left corner, y down.
#include "autodrone/planner/grid.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace autodrone::planner {

struct ScenQuery {
  int line = 0;            ///< 1-based line in the file
  int bucket = 0;
  std::string map;         ///< the map file it names
  int width = 0, height = 0;  ///< of that map, cells
  Cell start, goal;        ///< cells, the file's frame: x right, y down from the top row
  double optimal = 0;      ///< the file's optimal length, in cells (8-connected, or octile)
};

/// Parses .scen text; `source` names it in errors. Throws MapError naming the
/// source, the line and what is wrong.
std::vector<ScenQuery> parse_scen(std::string_view text, std::string_view source);
/// Reads a .scen file (see parse_scen). Throws MapError if it cannot be read.
std::vector<ScenQuery> load_scen(const std::filesystem::path& file);
/// A query's endpoints as cell centres in metres, in the grid's frame (origin
/// at the lower-left corner, y up), for cells of `cell_size_m` metres.
std::pair<Vec2, Vec2> scen_endpoints(const ScenQuery& q, double cell_size_m = 1.0);
/// Throws MapError naming the source and line of the first query whose map
/// size differs from the grid's.
void check_scen_matches(const std::vector<ScenQuery>& queries, const Grid& grid, std::string_view source);

}  // namespace autodrone::planner
