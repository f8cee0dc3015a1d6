#include "autodrone/draw/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace autodrone::draw {
namespace {

const Rgb kInk{40, 40, 40};
const Rgb kGrid{225, 225, 225};

struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  double p0 = 0, p1 = 1;  // pixel ends (p0 at lo)
  double at(double v) const {
    if (log) {
      const double l = std::log10(std::max(v, std::pow(10.0, lo)));
      return p0 + (p1 - p0) * (l - lo) / (hi - lo);
    }
    return p0 + (p1 - p0) * (v - lo) / (hi - lo);
  }
};

// The axis range of the values, padded, in log10 units on a log axis.
std::pair<double, double> range(const std::vector<double>& v, bool log, bool from_zero) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v) {
    if (!std::isfinite(x) || (log && x <= 0)) continue;
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  if (!std::isfinite(lo)) return log ? std::pair{0.0, 1.0} : std::pair{0.0, 1.0};
  if (log) {
    double l0 = std::floor(std::log10(lo)), l1 = std::ceil(std::log10(hi));
    if (l1 <= l0) l1 = l0 + 1;
    return {l0, l1};
  }
  if (from_zero) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  if (hi <= lo) hi = lo + 1;
  const std::vector<double> t = ticks(lo, hi, false);
  return {std::min(lo, t.front()), std::max(hi, t.back())};
}

}  // namespace

std::vector<double> ticks(double lo, double hi, bool log, int target) {
  std::vector<double> out;
  if (!(hi > lo)) return {lo};
  if (log) {
    // lo and hi are log10 exponents here; one tick a power of ten, thinned to ~target.
    const int e0 = static_cast<int>(std::floor(lo)), e1 = static_cast<int>(std::ceil(hi));
    const int stride = std::max(1, (e1 - e0 + target - 1) / std::max(target, 1));
    for (int e = e0; e <= e1; e += stride) out.push_back(std::pow(10.0, e));
    return out;
  }
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  const double first = std::floor(lo / step) * step, last = std::ceil(hi / step) * step;
  for (double v = first; v <= last + step / 2; v += step) out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return out;
}

std::string tick_label(double v) {
  char buf[32];
  const double a = std::abs(v);
  if (a >= 1e6 && a < 1e15)
    std::snprintf(buf, sizeof buf, "%gM", v / 1e6);
  else if (a >= 1e4 && a < 1e6)
    std::snprintf(buf, sizeof buf, "%gk", v / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void draw_chart(Canvas& c, const ChartDef& def, double x, double y, double w, double h) {
  std::size_t named = 0, longest = 0;
  for (const Series& s : def.series)
    if (!s.name.empty()) ++named, longest = std::max(longest, s.name.size());
  const double legend_w = def.legend_outside && named ? 36 + 5.2 * static_cast<double>(longest) : 0.0;
  const double left = x + 58, right = x + w - 14 - legend_w, top = y + (def.title.empty() ? 14 : 30);
  const bool bars = !def.bars.empty();
  const double bottom = y + h - (bars ? 62 : 44);
  if (!def.title.empty()) c.text({x + w / 2, y + 18}, def.title, 13, kInk, Anchor::middle);

  std::vector<double> xs, ys;
  for (const Series& s : def.series) {
    for (auto [px, py] : s.points) xs.push_back(px), ys.push_back(py);
    for (auto [lo, hi] : s.spread) ys.push_back(lo), ys.push_back(hi);
  }
  for (const Bar& b : def.bars) ys.push_back(b.value);
  for (const Reference& r : def.references) ys.push_back(r.y);
  const bool empty = bars ? def.bars.empty() : xs.empty();

  Axis ax, ay;
  ay.log = def.log_y;
  std::tie(ay.lo, ay.hi) = range(ys, def.log_y, bars);
  if (!def.log_y && !bars) {  // a little room, so that points at a round extreme do not sit on the frame
    const double pad = 0.03 * (ay.hi - ay.lo);
    ay.hi += pad;
    if (ay.lo != 0) ay.lo -= pad;
  }
  ay.p0 = bottom, ay.p1 = top;
  if (bars) {
    ax.lo = 0, ax.hi = static_cast<double>(def.bars.size());
  } else if (!def.x_categories.empty()) {
    ax.lo = -0.5, ax.hi = static_cast<double>(def.x_categories.size()) - 0.5;
  } else {
    ax.log = def.log_x;
    std::tie(ax.lo, ax.hi) = range(xs, def.log_x, false);
  }
  ax.p0 = left, ax.p1 = right;

  // Grid and ticks.
  const std::vector<double> yt = ticks(ay.lo, ay.hi, ay.log);
  for (double v : yt) {
    const double py = ay.at(v);
    if (py < top - 0.5 || py > bottom + 0.5) continue;
    c.line({left, py}, {right, py}, {kGrid, 1});
    c.text({left - 5, py + 4}, tick_label(v) + def.y_suffix, 10, kInk, Anchor::end);
  }
  if (!bars && !def.x_categories.empty())
    for (std::size_t k = 0; k < def.x_categories.size(); ++k) {
      const double px = ax.at(static_cast<double>(k));
      c.line({px, bottom}, {px, bottom + 4}, {kInk, 1});
      c.text({px, bottom + 16}, def.x_categories[k], 10, kInk, Anchor::middle);
    }
  else if (!bars)
    for (double v : ticks(ax.lo, ax.hi, ax.log)) {
      const double px = ax.at(v);
      if (px < left - 0.5 || px > right + 0.5) continue;
      c.line({px, bottom}, {px, bottom + 4}, {kInk, 1});
      c.text({px, bottom + 16}, tick_label(v), 10, kInk, Anchor::middle);
    }
  c.frame(left, top, right - left, bottom - top, {kInk, 1});
  if (!def.x_label.empty()) c.text({(left + right) / 2, y + h - 8}, def.x_label, 11, kInk, Anchor::middle);
  if (!def.y_label.empty()) c.text({x + 14, (top + bottom) / 2}, def.y_label, 11, kInk, Anchor::middle, true);
  if (empty) {
    c.text({(left + right) / 2, (top + bottom) / 2}, "no data", 12, kInk, Anchor::middle);
    return;
  }

  for (const Reference& r : def.references) {
    const double py = ay.at(r.y);
    c.line({left, py}, {right, py}, {r.colour, 1.5, 1, 5, 3});
    c.text({right - 4, py - 4}, r.label, 10, r.colour, Anchor::end);
  }

  if (bars) {
    const double slot = (right - left) / static_cast<double>(def.bars.size());
    for (std::size_t k = 0; k < def.bars.size(); ++k) {
      const Bar& b = def.bars[k];
      const double bx = left + slot * (static_cast<double>(k) + 0.15), py = ay.at(b.value);
      c.rect(bx, std::min(py, bottom), slot * 0.7, std::abs(bottom - py), b.colour);
      c.text({bx + slot * 0.35, bottom + 14}, b.label, 10, kInk, Anchor::middle);
      if (!b.note.empty()) c.text({bx + slot * 0.35, bottom + 27}, b.note, 10, kInk, Anchor::middle);
    }
    return;
  }

  for (const Series& s : def.series) {
    std::vector<Point> pts;
    for (auto [px, py] : s.points) pts.push_back({ax.at(px), ay.at(py)});
    for (std::size_t i = 0; i < s.spread.size() && i < s.points.size(); ++i) {
      const double px = pts[i].x, lo = ay.at(s.spread[i].first), hi = ay.at(s.spread[i].second);
      c.line({px, lo}, {px, hi}, {s.colour, 1.2});
      c.line({px - 4, lo}, {px + 4, lo}, {s.colour, 1.2});
      c.line({px - 4, hi}, {px + 4, hi}, {s.colour, 1.2});
    }
    if (pts.size() >= 2) c.polyline(pts, {s.colour, 2, 1, s.dashed ? 6.0 : 0.0, s.dashed ? 4.0 : 0.0});
    for (const Point& p : pts) c.circle(p, 3, s.colour);
  }
  // The legend's backing, so lines under it do not cross its text.
  const double lx = def.legend_outside ? right + 6 : left;
  if (named && !def.legend_outside)
    c.rect(left + 4, top + 4, 32 + 6.0 * static_cast<double>(longest), 14.0 * static_cast<double>(named) + 4, {255, 255, 255}, 0.85);
  int legend = 0;
  for (const Series& s : def.series) {
    if (!s.name.empty()) {
      const double ly = top + 14 + 14 * legend++;
      c.line({lx + 8, ly - 4}, {lx + 24, ly - 4}, {s.colour, 2, 1, s.dashed ? 6.0 : 0.0, s.dashed ? 4.0 : 0.0});
      c.text({lx + 28, ly}, s.name, 10, s.colour);
    }
  }
}

void write_plot(const Canvas& canvas, const std::string& stem) {
  std::string error;
  if (!canvas.write_svg(stem + ".svg", &error) || !canvas.write_png(stem + ".png", &error)) throw std::runtime_error(error);
}

}  // namespace autodrone::draw
