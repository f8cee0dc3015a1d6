#pragma once
// A small 2D drawing surface that writes the same picture twice: as an SVG
// document (vector, for the browser and the README) and as a PNG (rasterised
// here, antialiased, written by stb_image_write). Pictures of runs and the
// bench programs' plots are both drawn on it, so the two formats never drift.
//
// Coordinates are pixels, origin at the top-left corner, y down (SVG's frame).
// Depends on stb only: no planner, no simulation, no DDS.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace autodrone::draw {

/// An sRGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};
/// "#rrggbb" (or "rrggbb") to a colour; black for anything else.
Rgb rgb(const std::string& hex);
/// The colour as "#rrggbb".
std::string hex(const Rgb& c);
/// A colour of a qualitative palette (10 colours, Tableau's), by index modulo 10.
Rgb palette(int index);

/// A point in pixels.
struct Point {
  double x = 0, y = 0;
};

enum class Anchor { start, middle, end };

/// Line style: stroke colour, width in pixels, opacity in [0, 1], optional dash
/// (dash and gap lengths in pixels; 0 = solid).
struct Stroke {
  Rgb colour{0, 0, 0};
  double width = 1;
  double opacity = 1;
  double dash = 0;
  double gap = 0;
};

/// The drawing: a list of primitives in paint order.
class Canvas {
 public:
  /// A width x height pixel surface (each >= 1, at most 16384) filled with `background`.
  Canvas(int width, int height, Rgb background = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }

  /// A filled axis-aligned rectangle; `opacity` in [0, 1]. A `crisp` one has
  /// its edges on whole pixels (no antialiasing), so rectangles that tile an
  /// area, such as map cells, leave no seams between them.
  void rect(double x, double y, double w, double h, Rgb fill, double opacity = 1, bool crisp = false);
  /// An unfilled rectangle outline.
  void frame(double x, double y, double w, double h, const Stroke& stroke);
  /// A polyline through the points (two or more), round joins and caps.
  void polyline(const std::vector<Point>& points, const Stroke& stroke);
  /// A straight segment.
  void line(Point a, Point b, const Stroke& stroke) { polyline({a, b}, stroke); }
  /// A disc of radius r pixels, filled, with an optional outline (width 0 = none).
  void circle(Point centre, double r, Rgb fill, double opacity = 1, const Stroke& outline = {{0, 0, 0}, 0});
  /// Text with its baseline at y, `size` pixels tall (cap height about 0.7 size).
  /// The PNG draws it with stb_easy_font (ASCII); the SVG as sans-serif text.
  /// `vertical` turns it 90 degrees counter-clockwise about (x, y).
  void text(Point at, const std::string& s, double size, Rgb colour, Anchor anchor = Anchor::start, bool vertical = false);
  /// An RGB image of iw x ih pixels (3 bytes a pixel, rows top to bottom) scaled
  /// into the rectangle, nearest sample (for maps with too many cells for vector rects).
  void image(double x, double y, double w, double h, int iw, int ih, std::vector<std::uint8_t> rgb_pixels);

  /// The picture as a standalone SVG document.
  std::string svg() const;
  /// The picture rasterised: width x height x 3 bytes, rows top to bottom.
  std::vector<std::uint8_t> raster() const;
  /// Writes raster() as a PNG file; false with `error` set if it cannot.
  bool write_png(const std::string& path, std::string* error = nullptr) const;
  /// Writes svg() to a file; false with `error` set if it cannot.
  bool write_svg(const std::string& path, std::string* error = nullptr) const;

  /// Number of primitives drawn so far.
  std::size_t size() const { return items_.size(); }

 private:
  enum class Kind { rect, polyline, circle, text, image };
  struct Item {
    Kind kind = Kind::rect;
    std::vector<Point> points;   // polyline; a rect or image has its corner and size in x, y, w, h
    double x = 0, y = 0, w = 0, h = 0, r = 0;
    Rgb fill;
    double opacity = 1;
    Stroke stroke;
    std::string text;
    double size = 0;
    Anchor anchor = Anchor::start;
    bool vertical = false;
    bool crisp = false;
    int iw = 0, ih = 0;
    std::vector<std::uint8_t> pixels;
  };
  int width_, height_;
  Rgb background_;
  std::vector<Item> items_;
};

}  // namespace autodrone::draw
