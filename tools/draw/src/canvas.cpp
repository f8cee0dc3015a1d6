#include "autodrone/draw/canvas.hpp"

#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace autodrone::draw {
namespace {

// stb_easy_font's glyphs are about 7 units from cap to baseline; a text of
// `size` pixels is drawn at size / kFontUnits per unit.
constexpr double kFontUnits = 10.0;
constexpr double kCapUnits = 7.0;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s(buf);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t b0 = in[i], b1 = i + 1 < in.size() ? in[i + 1] : 0, b2 = i + 2 < in.size() ? in[i + 2] : 0;
    const std::uint32_t v = b0 << 16 | b1 << 8 | b2;
    out += k[v >> 18 & 63];
    out += k[v >> 12 & 63];
    out += i + 1 < in.size() ? k[v >> 6 & 63] : '=';
    out += i + 2 < in.size() ? k[v & 63] : '=';
  }
  return out;
}

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* p = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}

std::vector<std::uint8_t> png_bytes(int w, int h, const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> out;
  if (!stbi_write_png_to_func(append_bytes, &out, w, h, 3, rgb.data(), w * 3)) throw std::runtime_error("stb_image_write could not encode the PNG");
  return out;
}

// The text's quads in font units, relative to the top-left of its box.
struct Quad {
  double x0, y0, x1, y1;
};
std::vector<Quad> glyph_quads(const std::string& s, double* width_units) {
  std::string ascii;
  for (char c : s) ascii += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) ? '?' : c;
  std::vector<char> text(ascii.begin(), ascii.end());
  text.push_back('\0');
  *width_units = stb_easy_font_width(text.data());
  std::vector<char> buffer(ascii.size() * 400 + 64);
  const int quads = stb_easy_font_print(0, 0, text.data(), nullptr, buffer.data(), static_cast<int>(buffer.size()));
  std::vector<Quad> out;
  out.reserve(static_cast<std::size_t>(quads));
  for (int q = 0; q < quads; ++q) {
    // Four vertices of 16 bytes each (x, y, z floats and 4 colour bytes).
    const char* v = buffer.data() + static_cast<std::ptrdiff_t>(q) * 64;
    float x0, y0, x1, y1;
    std::memcpy(&x0, v, 4);
    std::memcpy(&y0, v + 4, 4);
    std::memcpy(&x1, v + 32, 4);
    std::memcpy(&y1, v + 36, 4);
    out.push_back({std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)});
  }
  return out;
}

// Splits a polyline into its dashes (or returns it whole when solid).
std::vector<std::vector<Point>> dashes(const std::vector<Point>& pts, double dash, double gap) {
  if (dash <= 0 || gap <= 0) return {pts};
  std::vector<std::vector<Point>> out;
  std::vector<Point> current{pts.front()};
  bool on = true;
  double left = dash;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    Point a = pts[i - 1];
    const Point b = pts[i];
    double seg = std::hypot(b.x - a.x, b.y - a.y);
    while (seg > left) {
      const double t = left / seg;
      const Point m{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
      if (on) {
        current.push_back(m);
        out.push_back(current);
        current.clear();
      } else {
        current = {m};
      }
      on = !on;
      seg -= left;
      a = m;
      left = on ? dash : gap;
    }
    left -= seg;
    if (on) current.push_back(b);
  }
  if (on && current.size() >= 2) out.push_back(current);
  return out;
}

}  // namespace

Rgb rgb(const std::string& hex_text) {
  std::string h = hex_text;
  if (!h.empty() && h[0] == '#') h.erase(0, 1);
  if (h.size() != 6 || h.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) return {};
  const unsigned long v = std::stoul(h, nullptr, 16);
  return {static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 8 & 255), static_cast<std::uint8_t>(v & 255)};
}

std::string hex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

Rgb palette(int index) {
  static const char* k[10] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return rgb(k[((index % 10) + 10) % 10]);
}

Canvas::Canvas(int width, int height, Rgb background) : width_(width), height_(height), background_(background) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw std::invalid_argument("canvas size " + std::to_string(width) + " x " + std::to_string(height) + " is outside 1..16384 pixels");
}

void Canvas::rect(double x, double y, double w, double h, Rgb fill, double opacity, bool crisp) {
  Item it;
  it.kind = Kind::rect;
  it.x = x, it.y = y, it.w = w, it.h = h, it.fill = fill, it.opacity = opacity, it.crisp = crisp;
  items_.push_back(std::move(it));
}

void Canvas::frame(double x, double y, double w, double h, const Stroke& stroke) {
  polyline({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}, {x, y}}, stroke);
}

void Canvas::polyline(const std::vector<Point>& points, const Stroke& stroke) {
  if (points.size() < 2 || stroke.width <= 0) return;
  Item it;
  it.kind = Kind::polyline;
  it.points = points;
  it.stroke = stroke;
  items_.push_back(std::move(it));
}

void Canvas::circle(Point centre, double r, Rgb fill, double opacity, const Stroke& outline) {
  Item it;
  it.kind = Kind::circle;
  it.x = centre.x, it.y = centre.y, it.r = r, it.fill = fill, it.opacity = opacity, it.stroke = outline;
  items_.push_back(std::move(it));
}

void Canvas::text(Point at, const std::string& s, double size, Rgb colour, Anchor anchor, bool vertical) {
  Item it;
  it.kind = Kind::text;
  it.x = at.x, it.y = at.y, it.text = s, it.size = size, it.fill = colour, it.anchor = anchor, it.vertical = vertical;
  items_.push_back(std::move(it));
}

void Canvas::image(double x, double y, double w, double h, int iw, int ih, std::vector<std::uint8_t> rgb_pixels) {
  if (iw < 1 || ih < 1 || rgb_pixels.size() != static_cast<std::size_t>(iw) * static_cast<std::size_t>(ih) * 3)
    throw std::invalid_argument("image pixels do not match its " + std::to_string(iw) + " x " + std::to_string(ih) + " size");
  Item it;
  it.kind = Kind::image;
  it.x = x, it.y = y, it.w = w, it.h = h, it.iw = iw, it.ih = ih, it.pixels = std::move(rgb_pixels);
  items_.push_back(std::move(it));
}

std::string Canvas::svg() const {
  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height_ << "\" viewBox=\"0 0 " << width_ << ' ' << height_
     << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"" << hex(background_) << "\"/>\n";
  auto stroke_attrs = [&](const Stroke& s) {
    os << " stroke=\"" << hex(s.colour) << "\" stroke-width=\"" << num(s.width) << '"';
    if (s.opacity < 1) os << " stroke-opacity=\"" << num(s.opacity) << '"';
    if (s.dash > 0 && s.gap > 0) os << " stroke-dasharray=\"" << num(s.dash) << ',' << num(s.gap) << '"';
  };
  for (const Item& it : items_) {
    switch (it.kind) {
      case Kind::rect:
        os << "<rect x=\"" << num(it.x) << "\" y=\"" << num(it.y) << "\" width=\"" << num(it.w) << "\" height=\"" << num(it.h) << "\" fill=\""
           << hex(it.fill) << '"';
        if (it.opacity < 1) os << " fill-opacity=\"" << num(it.opacity) << '"';
        if (it.crisp) os << " shape-rendering=\"crispEdges\"";
        os << "/>\n";
        break;
      case Kind::polyline:
        os << "<polyline fill=\"none\" stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"";
        for (std::size_t i = 0; i < it.points.size(); ++i) os << (i ? " " : "") << num(it.points[i].x) << ',' << num(it.points[i].y);
        os << '"';
        stroke_attrs(it.stroke);
        os << "/>\n";
        break;
      case Kind::circle:
        os << "<circle cx=\"" << num(it.x) << "\" cy=\"" << num(it.y) << "\" r=\"" << num(it.r) << "\" fill=\"" << hex(it.fill) << '"';
        if (it.opacity < 1) os << " fill-opacity=\"" << num(it.opacity) << '"';
        if (it.stroke.width > 0) stroke_attrs(it.stroke);
        os << "/>\n";
        break;
      case Kind::text: {
        const char* anchor = it.anchor == Anchor::middle ? "middle" : it.anchor == Anchor::end ? "end" : "start";
        os << "<text x=\"" << num(it.x) << "\" y=\"" << num(it.y) << "\" font-size=\"" << num(it.size) << "\" fill=\"" << hex(it.fill)
           << "\" text-anchor=\"" << anchor << '"';
        if (it.vertical) os << " transform=\"rotate(-90 " << num(it.x) << ' ' << num(it.y) << ")\"";
        os << '>' << escape(it.text) << "</text>\n";
        break;
      }
      case Kind::image:
        os << "<image x=\"" << num(it.x) << "\" y=\"" << num(it.y) << "\" width=\"" << num(it.w) << "\" height=\"" << num(it.h)
           << "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" href=\"data:image/png;base64,"
           << base64(png_bytes(it.iw, it.ih, it.pixels)) << "\"/>\n";
        break;
    }
  }
  os << "</svg>\n";
  return os.str();
}

// Rasterises the items in order: each item's coverage (0..1 a pixel, with a
// pixel-wide antialiased edge) is gathered into a scratch mask over its
// bounding box, then blended once, so a polyline's joints are not painted twice.
struct Painter {
  int w, h;
  std::vector<float> colour;  // w * h * 3, linear blend in sRGB values 0..255
  std::vector<float> mask;    // w * h coverage of the item being drawn
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // touched box of the mask, inclusive

  Painter(int width, int height, Rgb bg)
      : w(width), h(height), colour(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3), mask(colour.size() / 3, 0.f) {
    for (std::size_t i = 0; i < mask.size(); ++i) {
      colour[3 * i] = bg.r;
      colour[3 * i + 1] = bg.g;
      colour[3 * i + 2] = bg.b;
    }
  }
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x); }
  void touch(int x, int y, float c) {
    if (c <= 0) return;
    float& m = mask[at(x, y)];
    m = std::max(m, std::min(c, 1.f));
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
  void begin() { x0 = w, y0 = h, x1 = -1, y1 = -1; }
  void blend(Rgb c, double opacity) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        float& m = mask[at(x, y)];
        if (m <= 0) continue;
        const float a = m * static_cast<float>(std::clamp(opacity, 0.0, 1.0));
        float* p = &colour[3 * at(x, y)];
        p[0] += (c.r - p[0]) * a;
        p[1] += (c.g - p[1]) * a;
        p[2] += (c.b - p[2]) * a;
        m = 0;
      }
  }
  // Fractional coverage of an axis-aligned box.
  void box(double bx0, double by0, double bx1, double by1) {
    if (bx1 <= bx0 || by1 <= by0) return;
    const int ix0 = std::max(0, static_cast<int>(std::floor(bx0))), ix1 = std::min(w - 1, static_cast<int>(std::ceil(bx1)) - 1);
    const int iy0 = std::max(0, static_cast<int>(std::floor(by0))), iy1 = std::min(h - 1, static_cast<int>(std::ceil(by1)) - 1);
    for (int y = iy0; y <= iy1; ++y) {
      const double cy = std::min<double>(by1, y + 1) - std::max<double>(by0, y);
      for (int x = ix0; x <= ix1; ++x) {
        const double cx = std::min<double>(bx1, x + 1) - std::max<double>(bx0, x);
        // Boxes of one item may abut (a text's quads): add, do not take the maximum.
        float& m = mask[at(x, y)];
        m = std::min(1.f, m + static_cast<float>(cx * cy));
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
  }
  // A capsule round the segment a-b of half-width r: rows are scanned only
  // across the band where the infinite line is within reach.
  void segment(Point a, Point b, double r) {
    const double reach = r + 0.5;
    const double minx = std::min(a.x, b.x) - reach, maxx = std::max(a.x, b.x) + reach;
    const double miny = std::min(a.y, b.y) - reach, maxy = std::max(a.y, b.y) + reach;
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    const double len = std::sqrt(len2);
    const double nx = len > 0 ? -dy / len : 0, ny = len > 0 ? dx / len : 1;
    const int iy0 = std::max(0, static_cast<int>(std::floor(miny))), iy1 = std::min(h - 1, static_cast<int>(std::ceil(maxy)));
    for (int y = iy0; y <= iy1; ++y) {
      const double py = y + 0.5;
      double lo = minx, hi = maxx;
      if (len > 0 && std::abs(nx) > 1e-9) {
        // |nx (px - ax) + ny (py - ay)| <= reach, solved for px.
        const double c = ny * (py - a.y);
        const double u = (-reach - c) / nx + a.x, v = (reach - c) / nx + a.x;
        lo = std::max(lo, std::min(u, v) - 1), hi = std::min(hi, std::max(u, v) + 1);
      }
      const int ix0 = std::max(0, static_cast<int>(std::floor(lo))), ix1 = std::min(w - 1, static_cast<int>(std::ceil(hi)));
      for (int x = ix0; x <= ix1; ++x) {
        const double px = x + 0.5;
        double t = len2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0;
        t = std::clamp(t, 0.0, 1.0);
        const double d = std::hypot(px - (a.x + t * dx), py - (a.y + t * dy));
        touch(x, y, static_cast<float>(r + 0.5 - d));
      }
    }
  }
  void disc(Point c, double r, double ring_width) {
    const double reach = r + ring_width / 2 + 0.5;
    const int ix0 = std::max(0, static_cast<int>(std::floor(c.x - reach))), ix1 = std::min(w - 1, static_cast<int>(std::ceil(c.x + reach)));
    const int iy0 = std::max(0, static_cast<int>(std::floor(c.y - reach))), iy1 = std::min(h - 1, static_cast<int>(std::ceil(c.y + reach)));
    for (int y = iy0; y <= iy1; ++y)
      for (int x = ix0; x <= ix1; ++x) {
        const double d = std::hypot(x + 0.5 - c.x, y + 0.5 - c.y);
        touch(x, y, static_cast<float>(ring_width > 0 ? ring_width / 2 + 0.5 - std::abs(d - r) : r + 0.5 - d));
      }
  }
};

std::vector<std::uint8_t> Canvas::raster() const {
  Painter p(width_, height_, background_);
  for (const Item& it : items_) {
    p.begin();
    switch (it.kind) {
      case Kind::rect:
        if (it.crisp)
          p.box(std::round(it.x), std::round(it.y), std::round(it.x + it.w), std::round(it.y + it.h));
        else
          p.box(it.x, it.y, it.x + it.w, it.y + it.h);
        p.blend(it.fill, it.opacity);
        break;
      case Kind::polyline: {
        const double r = std::max(it.stroke.width, 0.5) / 2;
        for (const auto& piece : dashes(it.points, it.stroke.dash, it.stroke.gap))
          for (std::size_t i = 1; i < piece.size(); ++i) p.segment(piece[i - 1], piece[i], r);
        p.blend(it.stroke.colour, it.stroke.opacity);
        break;
      }
      case Kind::circle:
        p.disc({it.x, it.y}, it.r, 0);
        p.blend(it.fill, it.opacity);
        if (it.stroke.width > 0) {
          p.begin();
          p.disc({it.x, it.y}, it.r, it.stroke.width);
          p.blend(it.stroke.colour, it.stroke.opacity);
        }
        break;
      case Kind::text: {
        double width_units = 0;
        const std::vector<Quad> quads = glyph_quads(it.text, &width_units);
        const double s = it.size / kFontUnits;
        const double shift = it.anchor == Anchor::middle ? width_units / 2 : it.anchor == Anchor::end ? width_units : 0;
        for (const Quad& q : quads) {
          // Font units relative to the anchor: along the text, and down from the cap line.
          const double u0 = (q.x0 - shift) * s, u1 = (q.x1 - shift) * s;
          const double v0 = (q.y0 - kCapUnits) * s, v1 = (q.y1 - kCapUnits) * s;
          if (it.vertical)  // turned counter-clockwise: along the text is up the screen
            p.box(it.x + v0, it.y - u1, it.x + v1, it.y - u0);
          else
            p.box(it.x + u0, it.y + v0, it.x + u1, it.y + v1);
        }
        p.blend(it.fill, 1);
        break;
      }
      case Kind::image: {
        if (it.w <= 0 || it.h <= 0) break;
        const int ix0 = std::max(0, static_cast<int>(std::floor(it.x))), ix1 = std::min(width_ - 1, static_cast<int>(std::ceil(it.x + it.w)) - 1);
        const int iy0 = std::max(0, static_cast<int>(std::floor(it.y))), iy1 = std::min(height_ - 1, static_cast<int>(std::ceil(it.y + it.h)) - 1);
        for (int y = iy0; y <= iy1; ++y)
          for (int x = ix0; x <= ix1; ++x) {
            const int sx = std::clamp(static_cast<int>((x + 0.5 - it.x) / it.w * it.iw), 0, it.iw - 1);
            const int sy = std::clamp(static_cast<int>((y + 0.5 - it.y) / it.h * it.ih), 0, it.ih - 1);
            const std::uint8_t* src = &it.pixels[(static_cast<std::size_t>(sy) * static_cast<std::size_t>(it.iw) + static_cast<std::size_t>(sx)) * 3];
            float* dst = &p.colour[3 * p.at(x, y)];
            dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
          }
        break;
      }
    }
  }
  std::vector<std::uint8_t> out(p.colour.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint8_t>(std::lround(std::clamp(p.colour[i], 0.f, 255.f)));
  return out;
}

bool Canvas::write_png(const std::string& path, std::string* error) const {
  const std::vector<std::uint8_t> px = raster();
  if (!stbi_write_png(path.c_str(), width_, height_, 3, px.data(), width_ * 3)) {
    if (error) *error = path + ": cannot write the PNG";
    return false;
  }
  return true;
}

bool Canvas::write_svg(const std::string& path, std::string* error) const {
  const std::string doc = svg();
  std::ofstream out(path, std::ios::binary);
  out << doc;
  out.close();
  if (!out) {
    if (error) *error = path + ": cannot write the SVG";
    return false;
  }
  return true;
}

}  // namespace autodrone::draw
