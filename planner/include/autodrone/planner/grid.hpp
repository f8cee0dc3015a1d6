#pragma once
// The discretised area of the paper (section "Problem Design"): a grid of
// ceil(width/p) x ceil(height/p) square cells of side p metres, origin at the
// lower-left corner, x to the right, y up. A cell is either wholly blocked or
// free; a blocked cell carries the height of its obstacle in metres.

#include <Eigen/Core>

#include <span>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace autodrone::planner {

/// A point in metres in the world frame (origin at the map's lower-left corner).
using Vec2 = Eigen::Vector2d;

/// Thrown by the loaders for malformed input. what() names the source and line.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Integer cell coordinate: column x (0 = left), row y (0 = bottom).
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// An obstacle footprint in metres, convex or concave; it blocks every cell
/// that overlaps its convex hull with positive area (the paper's rule).
struct Polygon {
  std::vector<Vec2> points;  ///< at least one point, metres
  double height_m = 1e9;     ///< obstacle height in metres; "infinitely tall" by default
};

/// Occupancy grid: the constant model the planners are built from.
class Grid {
 public:
  Grid() = default;
  /// An all-free grid of width x height cells of side cell_size_m metres (> 0).
  Grid(int width, int height, double cell_size_m);

  /// Loads a MovingAI .map file: header "type", "height H", "width W", "map",
  /// then H lines of W characters, first line = TOP row. '.', 'G', 'S' are free,
  /// everything else blocked (height = default_height_m). Throws MapError naming
  /// the file and line.
  static Grid from_movingai(const std::filesystem::path& file, double cell_size_m = 1.0,
                            double default_height_m = 1e9);
  /// Parses MovingAI text (see from_movingai); `source` names it in errors.
  static Grid parse_movingai(std::string_view text, std::string_view source,
                             double cell_size_m = 1.0, double default_height_m = 1e9);
  /// An ASCII grid: one line per row, first line = TOP row, all lines the same
  /// length. '.', ' ', 'G', 'S', '0' are free; '#', '@', 'T', 'O', 'W', 'X' are
  /// blocked (default_height_m); digits '1'..'9' are blocked with height
  /// digit * 10 m. Throws MapError naming `source`, line and column.
  static Grid parse_ascii(std::string_view text, std::string_view source = "<ascii>",
                          double cell_size_m = 1.0, double default_height_m = 1e9);
  /// Rasterises polygons over a width_m x height_m area at precision p metres:
  /// ceil(width_m/p) x ceil(height_m/p) cells; a cell overlapped by a polygon's
  /// convex hull is blocked with the tallest overlapping height.
  static Grid from_polygons(double width_m, double height_m, double cell_size_m,
                            const std::vector<Polygon>& polygons);

  int width() const { return width_; }    ///< cells along x
  int height() const { return height_; }  ///< cells along y
  double cell_size() const { return cell_size_; }  ///< metres per cell side
  double width_m() const { return width_ * cell_size_; }
  double height_m() const { return height_ * cell_size_; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  /// True if the cell is blocked; cells outside the map count as blocked.
  bool blocked(int x, int y) const {
    return !inside(x, y) || blocked_[index(x, y)] != 0;
  }
  /// Row y (0 <= y < height) as one byte per cell, 1 blocked and 0 free.
  std::span<const std::uint8_t> blocked_row(int y) const {
    return {blocked_.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width_), static_cast<std::size_t>(width_)};
  }
  /// Obstacle height in metres (0 for free cells, +inf outside the map).
  double obstacle_height(int x, int y) const;
  /// Blocks (height_m > 0) or frees (height_m <= 0) one cell inside the map.
  void set(int x, int y, bool is_blocked, double height_m = 1e9);
  /// Blocks every cell overlapped by the polygon's convex hull (see Polygon).
  void add_polygon(const Polygon& polygon);
  /// Number of blocked cells.
  std::size_t blocked_count() const;

  /// The grid seen at altitude z metres: cells whose obstacle is taller than z.
  Grid at_altitude(double z_m) const;
  /// Conservative inflation by a clearance of r metres (>= 0): a cell stays free
  /// only if its closed square is at least r from every blocked cell's square,
  /// so any point of a free cell is >= r from every obstacle. r = 0 copies.
  Grid inflated(double clearance_m) const;

  /// The same area at k times the precision (k >= 1): each cell becomes k x k
  /// cells of side cell_size / k with its occupancy and height.
  Grid refined(int k) const;

  /// Cells overlapped (with positive area) by the convex hull of `points` (metres).
  std::vector<Cell> cells_under_hull(const std::vector<Vec2>& points) const;

  friend bool operator==(const Grid& a, const Grid& b) {
    return a.width_ == b.width_ && a.height_ == b.height_ && a.cell_size_ == b.cell_size_ &&
           a.blocked_ == b.blocked_ && a.heights_ == b.heights_;
  }

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  int width_ = 0;
  int height_ = 0;
  double cell_size_ = 1.0;
  std::vector<std::uint8_t> blocked_;
  std::vector<float> heights_;
};

/// Convex hull (counter-clockwise, no collinear points) of a point set; a hull of
/// fewer than 3 points is returned for degenerate input.
std::vector<Vec2> convex_hull(std::vector<Vec2> points);

}  // namespace autodrone::planner
