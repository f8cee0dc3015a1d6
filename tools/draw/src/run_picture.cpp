#include "autodrone/draw/run_picture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace autodrone::draw {
namespace {

constexpr double kHeader = 44, kFooter = 26, kMargin = 8;
const Rgb kOut{31, 119, 180}, kHome{255, 127, 14};
const Rgb kDelivered{44, 160, 44}, kRejected{214, 39, 40}, kCollision{200, 0, 0}, kLoss{255, 127, 14}, kFailure{0, 0, 0};
const Rgb kWall{70, 78, 90}, kMover{148, 103, 189};

// Obstacles from light (low) to dark (tall); walls of no given height darkest.
Rgb shade(float h, float lowest, float tallest) {
  if (h >= 1e8f) return kWall;
  const double t = tallest > lowest ? (h - lowest) / (tallest - lowest) : 0.5;
  const double v = 205 - 95 * t;
  return {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v + 4), static_cast<std::uint8_t>(v + 10)};
}

void mark_glyph(Canvas& c, MarkKind k, Point p, double s) {
  switch (k) {
    case MarkKind::base:
      c.rect(p.x - 5, p.y - 5, 10, 10, {0, 0, 0});
      c.rect(p.x - 3.5, p.y - 3.5, 7, 7, {255, 221, 0});
      break;
    case MarkKind::stop:
      c.circle(p, std::max(1.0, s * 0.25), {90, 90, 90}, 0.6);
      break;
    case MarkKind::delivery:
      c.circle(p, 3, kDelivered, 0.9, {{255, 255, 255}, 0.8});
      break;
    case MarkKind::rejection:
      c.line({p.x - 4, p.y - 4}, {p.x + 4, p.y + 4}, {kRejected, 2});
      c.line({p.x - 4, p.y + 4}, {p.x + 4, p.y - 4}, {kRejected, 2});
      break;
    case MarkKind::collision:
      c.circle(p, 7, kCollision, 0.35, {kCollision, 2});
      break;
    case MarkKind::separation_loss:
      c.circle(p, 6, kLoss, 0, {kLoss, 2});
      break;
    case MarkKind::failure:
      c.line({p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, {kFailure, 2.5});
      c.line({p.x - 5, p.y + 5}, {p.x + 5, p.y - 5}, {kFailure, 2.5});
      break;
  }
}

}  // namespace

int count_marks(const RunPicture& run, MarkKind kind) {
  return static_cast<int>(std::count_if(run.marks.begin(), run.marks.end(), [&](const Mark& m) { return m.kind == kind; }));
}

Canvas draw_run(const RunPicture& run) {
  const MapLayer& m = run.map;
  if (m.width < 1 || m.height < 1 || m.cell_m <= 0 || m.heights.size() != static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height))
    throw std::invalid_argument("the run's map has no cells, or its heights do not match its " + std::to_string(m.width) + " x " +
                                std::to_string(m.height) + " cells");
  const int longest = std::clamp(run.max_pixels, 64, 8192);
  const double wm = m.width * m.cell_m, hm = m.height * m.cell_m;
  const double scale = longest / std::max(wm, hm);  // pixels a metre
  const double mw = wm * scale, mh = hm * scale;
  const int W = static_cast<int>(std::ceil(std::max(mw, 720.0) + 2 * kMargin));
  const int H = static_cast<int>(std::ceil(mh + kHeader + kFooter + 2 * kMargin));
  Canvas c(W, H);
  const double ox = kMargin, oy = kHeader + kMargin;
  auto at = [&](double x, double y) { return Point{ox + x * scale, oy + (hm - y) * scale}; };

  // Header.
  c.text({kMargin, 18}, run.title, 15, {20, 20, 20});
  c.text({kMargin, 36}, run.figures, 11, {60, 60, 60});

  // Map: one rectangle a run of equal cells in a row, or one image for maps
  // with too many runs to keep the SVG small.
  float lowest = 1e30f, tallest = 0;
  for (float h : m.heights)
    if (h > 0 && h < 1e8f) lowest = std::min(lowest, h), tallest = std::max(tallest, h);
  c.rect(ox, oy, mw, mh, {255, 255, 255});
  std::size_t runs = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const float h = m.heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x)];
      if (h > 0 && (x == 0 || m.heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x) - 1] != h)) ++runs;
    }
  if (runs <= 30000) {
    for (int y = 0; y < m.height; ++y) {
      const float* row = &m.heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width)];
      for (int x = 0; x < m.width;) {
        int e = x + 1;
        while (e < m.width && row[e] == row[x]) ++e;
        if (row[x] > 0) {
          const Point p = at(x * m.cell_m, (y + 1) * m.cell_m);
          c.rect(p.x, p.y, (e - x) * m.cell_m * scale, m.cell_m * scale, shade(row[x], lowest, tallest), 1, true);
        }
        x = e;
      }
    }
  } else {
    std::vector<std::uint8_t> px(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) * 3, 255);
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        const float h = m.heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x)];
        if (h <= 0) continue;
        const Rgb s = shade(h, lowest, tallest);
        std::uint8_t* p = &px[(static_cast<std::size_t>(m.height - 1 - y) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x)) * 3];
        p[0] = s.r, p[1] = s.g, p[2] = s.b;
      }
    c.image(ox, oy, mw, mh, m.width, m.height, std::move(px));
  }
  c.frame(ox, oy, mw, mh, {{120, 120, 120}, 1});

  for (const MoverBox& b : run.movers) {
    const Point p = at(b.x - b.width / 2, b.y + b.depth / 2);
    c.rect(p.x, p.y, b.width * scale, b.depth * scale, kMover, 0.7);
  }

  // Tracks: split where the colour changes, so the way home has its own colour.
  const double track_width = std::clamp(longest / 900.0, 0.8, 2.0);
  for (const Track& t : run.tracks) {
    std::size_t i = 0;
    while (i + 1 < t.points.size()) {
      std::size_t j = i + 1;
      const bool home = t.points[i + 1].returning;
      while (j + 1 < t.points.size() && (run.colour_by == ColourBy::drone || t.points[j + 1].returning == home)) ++j;
      std::vector<Point> pts;
      for (std::size_t k = i; k <= j; ++k) pts.push_back(at(t.points[k].x, t.points[k].y));
      const Rgb colour = run.colour_by == ColourBy::drone ? palette(t.drone) : home ? kHome : kOut;
      c.polyline(pts, {colour, track_width, 0.55});
      i = j;
    }
  }

  // Marks: stops under deliveries under bases under the incidents.
  const MarkKind order[] = {MarkKind::stop, MarkKind::delivery, MarkKind::rejection, MarkKind::base, MarkKind::failure, MarkKind::separation_loss,
                            MarkKind::collision};
  for (MarkKind k : order)
    for (const Mark& mk : run.marks)
      if (mk.kind == k) {
        const Point p = at(mk.x, mk.y);
        mark_glyph(c, k, p, track_width * 4);
        if (k == MarkKind::base && !mk.label.empty()) c.text({p.x + 8, p.y - 6}, mk.label, 10, {0, 0, 0});
      }

  // Legend.
  double lx = kMargin;
  const double ly = H - kFooter / 2 - kMargin / 2;
  auto entry = [&](MarkKind k, const std::string& text) {
    mark_glyph(c, k, {lx + 6, ly - 3}, 6);
    c.text({lx + 16, ly + 1}, text, 10, {40, 40, 40});
    lx += 24 + 6.0 * static_cast<double>(text.size());
  };
  if (run.colour_by == ColourBy::phase) {
    c.line({lx, ly - 3}, {lx + 16, ly - 3}, {kOut, 2});
    c.text({lx + 20, ly + 1}, "to the order", 10, {40, 40, 40});
    lx += 100;
    c.line({lx, ly - 3}, {lx + 16, ly - 3}, {kHome, 2});
    c.text({lx + 20, ly + 1}, "home", 10, {40, 40, 40});
    lx += 56;
  } else {
    c.text({lx, ly + 1}, "tracks by drone;", 10, {40, 40, 40});
    lx += 108;
  }
  entry(MarkKind::base, "base");
  entry(MarkKind::delivery, "delivered (" + std::to_string(count_marks(run, MarkKind::delivery)) + ")");
  entry(MarkKind::rejection, "rejected (" + std::to_string(count_marks(run, MarkKind::rejection)) + ")");
  entry(MarkKind::collision, "collision (" + std::to_string(count_marks(run, MarkKind::collision)) + ")");
  entry(MarkKind::separation_loss, "separation lost (" + std::to_string(count_marks(run, MarkKind::separation_loss)) + ")");
  entry(MarkKind::failure, "failure (" + std::to_string(count_marks(run, MarkKind::failure)) + ")");
  return c;
}

}  // namespace autodrone::draw
