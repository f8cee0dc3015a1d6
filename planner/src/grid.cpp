#include "autodrone/planner/grid.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace autodrone::planner {
namespace {

std::string where(std::string_view source, int line) {
  return std::string(source) + ":" + std::to_string(line) + ": ";
}

// Splits text into lines, dropping a trailing '\r' (files written on Windows).
std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

int parse_header_int(std::string_view line, std::string_view key, std::string_view source, int lineno) {
  if (line.substr(0, key.size()) != key || line.size() <= key.size() || line[key.size()] != ' ')
    throw MapError(where(source, lineno) + "expected '" + std::string(key) + " N', got '" + std::string(line) + "'");
  std::string_view num = line.substr(key.size() + 1);
  int value = 0;
  auto [ptr, ec] = std::from_chars(num.data(), num.data() + num.size(), value);
  if (ec != std::errc() || ptr != num.data() + num.size() || value <= 0 || value > 1 << 16)
    throw MapError(where(source, lineno) + "bad " + std::string(key) + " '" + std::string(num) + "' (1..65536)");
  return value;
}

void check_cell_size(double p) {
  if (!(p > 0.0) || !std::isfinite(p)) throw MapError("cell size must be a positive finite number of metres");
}

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Whether a convex hull (ccw) overlaps the interior of a cell: a separating
// axis test in which a touching projection counts as separated. The hull's
// side of each test is the same for every cell, so it is computed once (the
// rasteriser asks this of every cell in the hull's bounding box).
class HullOverlap {
 public:
  explicit HullOverlap(const std::vector<Vec2>& hull) {
    hx0_ = std::numeric_limits<double>::infinity(), hy0_ = hx0_, hx1_ = -hx0_, hy1_ = -hx0_;
    for (const Vec2& p : hull) {
      hx0_ = std::min(hx0_, p.x()); hx1_ = std::max(hx1_, p.x());
      hy0_ = std::min(hy0_, p.y()); hy1_ = std::max(hy1_, p.y());
    }
    const std::size_t n = hull.size();
    for (std::size_t i = 0; i < n && n >= 2; ++i) {
      if (n == 2 && i == 1) break;  // a segment has one axis of its own
      Axis ax;
      ax.a = hull[i];
      const Vec2& b = hull[(i + 1) % n];
      ax.normal = Vec2(b.y() - ax.a.y(), ax.a.x() - b.x());  // outward for a ccw hull
      ax.hull_max = -std::numeric_limits<double>::infinity(), ax.hull_min = -ax.hull_max;
      for (const Vec2& p : hull) {
        const double d = ax.normal.dot(p - ax.a);
        ax.hull_max = std::max(ax.hull_max, d);
        ax.hull_min = std::min(ax.hull_min, d);
      }
      axes_.push_back(ax);
    }
  }

  /// True if the hull and the open square [x0,x1]x[y0,y1] intersect.
  bool overlaps_open_box(double x0, double y0, double x1, double y1) const {
    if (hx1_ <= x0 || hx0_ >= x1 || hy1_ <= y0 || hy0_ >= y1) return false;
    const Vec2 box[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    for (const Axis& ax : axes_) {
      double box_min = std::numeric_limits<double>::infinity(), box_max = -box_min;
      for (const Vec2& q : box) {
        const double d = ax.normal.dot(q - ax.a);
        box_min = std::min(box_min, d);
        box_max = std::max(box_max, d);
      }
      if (box_min >= ax.hull_max || box_max <= ax.hull_min) return false;
    }
    return true;
  }

 private:
  struct Axis {
    Vec2 a, normal;
    double hull_min = 0, hull_max = 0;
  };
  double hx0_, hy0_, hx1_, hy1_;
  std::vector<Axis> axes_;
};

}  // namespace

std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (const Vec2& p : pts) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

Grid::Grid(int width, int height, double cell_size_m) : width_(width), height_(height), cell_size_(cell_size_m) {
  check_cell_size(cell_size_m);
  if (width <= 0 || height <= 0) throw MapError("grid size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  blocked_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  heights_.assign(blocked_.size(), 0.0f);
}

double Grid::obstacle_height(int x, int y) const {
  if (!inside(x, y)) return std::numeric_limits<double>::infinity();
  return heights_[index(x, y)];
}

void Grid::set(int x, int y, bool is_blocked, double height_m) {
  if (!inside(x, y)) return;
  blocked_[index(x, y)] = is_blocked ? 1 : 0;
  heights_[index(x, y)] = is_blocked ? static_cast<float>(height_m) : 0.0f;
}

std::size_t Grid::blocked_count() const {
  return static_cast<std::size_t>(std::count(blocked_.begin(), blocked_.end(), std::uint8_t{1}));
}

Grid Grid::parse_movingai(std::string_view text, std::string_view source, double cell_size_m, double default_height_m) {
  check_cell_size(cell_size_m);
  auto lines = split_lines(text);
  if (lines.size() < 4) throw MapError(std::string(source) + ": too short for a MovingAI map (need type, height, width, map)");
  if (lines[0].substr(0, 5) != "type ") throw MapError(where(source, 1) + "expected 'type octile'");
  int h = parse_header_int(lines[1], "height", source, 2);
  int w = parse_header_int(lines[2], "width", source, 3);
  if (lines[3] != "map") throw MapError(where(source, 4) + "expected 'map'");
  if (lines.size() - 4 != static_cast<std::size_t>(h))
    throw MapError(std::string(source) + ": header says height " + std::to_string(h) + " but " +
                   std::to_string(lines.size() - 4) + " map lines follow");
  Grid g(w, h, cell_size_m);
  for (int row = 0; row < h; ++row) {
    std::string_view line = lines[4 + static_cast<std::size_t>(row)];
    if (line.size() != static_cast<std::size_t>(w))
      throw MapError(where(source, row + 5) + "line has " + std::to_string(line.size()) + " cells, header says width " + std::to_string(w));
    int y = h - 1 - row;  // first map line is the top row
    for (int x = 0; x < w; ++x) {
      char c = line[static_cast<std::size_t>(x)];
      bool free = c == '.' || c == 'G' || c == 'S';
      if (!free) g.set(x, y, true, default_height_m);
    }
  }
  return g;
}

Grid Grid::from_movingai(const std::filesystem::path& file, double cell_size_m, double default_height_m) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MapError(file.string() + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_movingai(ss.str(), file.string(), cell_size_m, default_height_m);
}

Grid Grid::parse_ascii(std::string_view text, std::string_view source, double cell_size_m, double default_height_m) {
  check_cell_size(cell_size_m);
  auto lines = split_lines(text);
  while (!lines.empty() && lines.front().empty()) lines.erase(lines.begin());
  if (lines.empty()) throw MapError(std::string(source) + ": empty grid");
  const std::size_t w = lines[0].size();
  if (w == 0) throw MapError(where(source, 1) + "empty row");
  Grid g(static_cast<int>(w), static_cast<int>(lines.size()), cell_size_m);
  for (std::size_t row = 0; row < lines.size(); ++row) {
    if (lines[row].size() != w)
      throw MapError(where(source, static_cast<int>(row) + 1) + "row has " + std::to_string(lines[row].size()) +
                     " cells, the first row has " + std::to_string(w));
    int y = static_cast<int>(lines.size() - 1 - row);
    for (std::size_t x = 0; x < w; ++x) {
      char c = lines[row][x];
      if (c == '.' || c == ' ' || c == 'G' || c == 'S' || c == '0') continue;
      if (c >= '1' && c <= '9') { g.set(static_cast<int>(x), y, true, (c - '0') * 10.0); continue; }
      if (c == '#' || c == '@' || c == 'T' || c == 'O' || c == 'W' || c == 'X') { g.set(static_cast<int>(x), y, true, default_height_m); continue; }
      throw MapError(where(source, static_cast<int>(row) + 1) + "column " + std::to_string(x + 1) + ": unknown cell character '" + std::string(1, c) + "'");
    }
  }
  return g;
}

std::vector<Cell> Grid::cells_under_hull(const std::vector<Vec2>& points) const {
  std::vector<Cell> out;
  if (points.empty()) return out;
  for (const Vec2& p : points)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) throw MapError("polygon point is not finite");
  std::vector<Vec2> hull = convex_hull(points);
  for (Vec2& p : hull) p /= cell_size_;  // work in cell units
  double x0 = hull[0].x(), x1 = x0, y0 = hull[0].y(), y1 = y0;
  for (const Vec2& p : hull) {
    x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
  }
  // Clamped before the conversion: a finite but huge coordinate does not fit an int.
  auto cell_of = [](double v) { return static_cast<int>(std::clamp(std::floor(v), -1e9, 1e9)); };
  int cx0 = std::max(0, cell_of(x0) - 1), cx1 = std::min(width_ - 1, cell_of(x1) + 1);
  int cy0 = std::max(0, cell_of(y0) - 1), cy1 = std::min(height_ - 1, cell_of(y1) + 1);
  const HullOverlap overlap(hull);
  for (int y = cy0; y <= cy1; ++y)
    for (int x = cx0; x <= cx1; ++x)
      if (overlap.overlaps_open_box(x, y, x + 1.0, y + 1.0)) out.push_back({x, y});
  return out;
}

void Grid::add_polygon(const Polygon& polygon) {
  for (const Cell& c : cells_under_hull(polygon.points)) {
    double h = std::max<double>(polygon.height_m, blocked(c.x, c.y) ? obstacle_height(c.x, c.y) : 0.0);
    set(c.x, c.y, true, h);
  }
}

Grid Grid::from_polygons(double width_m, double height_m, double cell_size_m, const std::vector<Polygon>& polygons) {
  check_cell_size(cell_size_m);
  if (!(width_m > 0) || !(height_m > 0) || !std::isfinite(width_m) || !std::isfinite(height_m))
    throw MapError("area size must be positive and finite");
  // A tiny tolerance keeps 100 m / 0.1 m from becoming 1001 cells by rounding.
  auto cells = [&](double extent) {
    const double n = std::ceil(extent / cell_size_m - 1e-9);
    if (n > 65536) throw MapError("area of " + std::to_string(extent) + " m is " + std::to_string(n) + " cells of " + std::to_string(cell_size_m) + " m: more than 65536 a side");
    return std::max(1, static_cast<int>(n));
  };
  Grid g(cells(width_m), cells(height_m), cell_size_m);
  for (const Polygon& poly : polygons) g.add_polygon(poly);
  return g;
}

Grid Grid::at_altitude(double z_m) const {
  Grid g = *this;
  for (std::size_t i = 0; i < blocked_.size(); ++i)
    if (g.blocked_[i] && g.heights_[i] <= z_m) { g.blocked_[i] = 0; g.heights_[i] = 0.0f; }
  return g;
}

Grid Grid::refined(int k) const {
  if (k < 1) throw MapError("refinement factor must be >= 1");
  if (k == 1) return *this;
  Grid g(width_ * k, height_ * k, cell_size_ / k);
  for (int y = 0; y < g.height_; ++y)
    for (int x = 0; x < g.width_; ++x) {
      const std::size_t i = index(x / k, y / k);
      if (blocked_[i]) g.set(x, y, true, heights_[i]);
    }
  return g;
}

Grid Grid::inflated(double clearance_m) const {
  if (!(clearance_m >= 0) || !std::isfinite(clearance_m)) throw MapError("clearance must be a finite number >= 0");
  Grid g = *this;
  if (clearance_m == 0) return g;
  const double r = clearance_m / cell_size_;
  const int k = static_cast<int>(std::ceil(r)) + 1;
  // Offsets (dx, dy) of the cells whose square lies closer than r to the square
  // of cell (0,0): the gap between squares i cells apart is max(0, |i| - 1).
  std::vector<Cell> offsets;
  for (int dy = -k; dy <= k; ++dy)
    for (int dx = -k; dx <= k; ++dx) {
      double gx = std::max(0, std::abs(dx) - 1), gy = std::max(0, std::abs(dy) - 1);
      if (gx * gx + gy * gy < r * r) offsets.push_back({dx, dy});
    }
  auto inner = [&](int x, int y) {  // blocked with all eight neighbours blocked (inside the map)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (!inside(x + dx, y + dy) || !blocked_[index(x + dx, y + dy)]) return false;
    return true;
  };
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      if (!blocked_[index(x, y)]) continue;
      const float h = heights_[index(x, y)];
      // An inner cell adds nothing: each offset o from it is a smaller offset
      // from the neighbour in o's direction, and the offset set only grows
      // towards smaller |dx|, |dy|. (Heights: an inner cell's own height still
      // counts where its neighbours are lower.)
      if (inner(x, y)) {
        bool lower_neighbour = false;
        for (int dy = -1; dy <= 1 && !lower_neighbour; ++dy)
          for (int dx = -1; dx <= 1; ++dx) lower_neighbour |= heights_[index(x + dx, y + dy)] < h;
        if (!lower_neighbour) continue;
      }
      for (const Cell& o : offsets) {
        int nx = x + o.x, ny = y + o.y;
        if (!inside(nx, ny)) continue;
        std::size_t i = g.index(nx, ny);
        if (!g.blocked_[i] || g.heights_[i] < h) { g.blocked_[i] = 1; g.heights_[i] = std::max(g.heights_[i], h); }
      }
    }
  return g;
}

}  // namespace autodrone::planner
