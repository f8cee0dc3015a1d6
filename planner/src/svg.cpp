#include "autodrone/planner/svg.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace autodrone::planner {
namespace {
std::string escape_xml(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}
}  // namespace

std::string render_svg(const Grid& grid, const std::vector<SvgPath>& paths, const SvgDef& def) {
  const int W = grid.width(), H = grid.height();
  const double px = def.max_pixels / std::max(W, H);  // pixels per cell
  const double p = grid.cell_size();
  const double margin = 12, caption = def.title.empty() ? 0 : 22;
  const double iw = W * px + 2 * margin, ih = H * px + 2 * margin + caption;
  auto X = [&](double xm) { return margin + xm / p * px; };
  auto Y = [&](double ym) { return margin + (H - ym / p) * px; };
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << iw << "\" height=\"" << ih << "\" viewBox=\"0 0 " << iw << " " << ih
     << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  os << "<rect x=\"" << margin << "\" y=\"" << margin << "\" width=\"" << W * px << "\" height=\"" << H * px
     << "\" fill=\"white\" stroke=\"black\" stroke-width=\"1\"/>\n<g fill=\"#9a9a9a\" stroke=\"none\" shape-rendering=\"crispEdges\">\n";
  // Obstacle cells, merged into horizontal runs to keep the file small.
  for (int y = 0; y < H; ++y) {
    int x = 0;
    while (x < W) {
      if (!grid.blocked(x, y)) { ++x; continue; }
      int b = x;
      while (x < W && grid.blocked(x, y)) ++x;
      os << "<rect x=\"" << margin + b * px << "\" y=\"" << margin + (H - 1 - y) * px << "\" width=\"" << (x - b) * px
         << "\" height=\"" << px << "\"/>\n";
    }
  }
  os << "</g>\n";
  if (def.grid_lines && px >= 4) {
    os << "<g stroke=\"#d0d0d0\" stroke-width=\"0.5\">\n";
    for (int x = 1; x < W; ++x)
      os << "<line x1=\"" << margin + x * px << "\" y1=\"" << margin << "\" x2=\"" << margin + x * px << "\" y2=\"" << margin + H * px << "\"/>\n";
    for (int y = 1; y < H; ++y)
      os << "<line x1=\"" << margin << "\" y1=\"" << margin + y * px << "\" x2=\"" << margin + W * px << "\" y2=\"" << margin + y * px << "\"/>\n";
    os << "</g>\n";
  }
  const double r = std::clamp(px * 0.25, 2.0, 6.0);
  for (const SvgPath& path : paths) {
    if (path.waypoints.empty()) continue;
    os << "<polyline fill=\"none\" stroke=\"" << path.color << "\" stroke-width=\"" << std::clamp(px * 0.12, 1.2, 3.0)
       << "\" stroke-linejoin=\"round\" points=\"";
    for (const Vec2& w : path.waypoints) os << X(w.x()) << "," << Y(w.y()) << " ";
    os << "\"/>\n";
    for (std::size_t i = 1; i + 1 < path.waypoints.size(); ++i)
      os << "<circle cx=\"" << X(path.waypoints[i].x()) << "\" cy=\"" << Y(path.waypoints[i].y()) << "\" r=\"" << r
         << "\" fill=\"none\" stroke=\"#1f5fd6\" stroke-width=\"1.5\"/>\n";
    const Vec2& s = path.waypoints.front();
    const Vec2& d = path.waypoints.back();
    os << "<circle cx=\"" << X(s.x()) << "\" cy=\"" << Y(s.y()) << "\" r=\"" << r * 1.3 << "\" fill=\"#1f5fd6\"/>\n";
    os << "<text x=\"" << X(s.x()) + r * 1.6 << "\" y=\"" << Y(s.y()) - r * 1.6 << "\" font-family=\"sans-serif\" font-size=\"13\">S</text>\n";
    os << "<circle cx=\"" << X(d.x()) << "\" cy=\"" << Y(d.y()) << "\" r=\"" << r * 1.3 << "\" fill=\"#1f5fd6\"/>\n";
    os << "<text x=\"" << X(d.x()) + r * 1.6 << "\" y=\"" << Y(d.y()) - r * 1.6 << "\" font-family=\"sans-serif\" font-size=\"13\">D</text>\n";
  }
  if (!def.title.empty())
    os << "<text x=\"" << margin << "\" y=\"" << ih - 8 << "\" font-family=\"sans-serif\" font-size=\"13\">" << escape_xml(def.title) << "</text>\n";
  os << "</svg>\n";
  return os.str();
}

}  // namespace autodrone::planner
