#pragma once
// Charts for the bench programs and the sweeps: lines with markers (and the
// spread across seeds as error bars), bars, reference lines; linear or log
// axes with round ticks. Drawn on a Canvas, so every plot comes as SVG and PNG.
#include "autodrone/draw/canvas.hpp"

#include <string>
#include <utility>
#include <vector>

namespace autodrone::draw {

/// One line of a chart, in data units.
struct Series {
  std::string name;                                   ///< legend text (empty: not in the legend)
  Rgb colour = palette(0);
  std::vector<std::pair<double, double>> points;      ///< (x, y), in the order drawn
  std::vector<std::pair<double, double>> spread;      ///< optional (low, high) of y per point: error bars
  bool dashed = false;
};

/// One bar of a bar chart; bars stand side by side in their order.
struct Bar {
  std::string label;  ///< under the bar
  std::string note;   ///< a second line under it (optional)
  double value = 0;
  Rgb colour = palette(0);
};

/// A horizontal line at y with a label at its right end (a ceiling, a target).
struct Reference {
  double y = 0;
  std::string label;
  Rgb colour{214, 39, 40};
};

struct ChartDef {
  std::string title;        ///< above the plot area (optional)
  std::string x_label, y_label;
  bool log_x = false;       ///< log10 axes; values <= 0 are clipped to the axis' low end
  bool log_y = false;
  std::string y_suffix;     ///< appended to the y tick labels ("x", " ms")
  std::vector<Series> series;
  /// When not empty: a categorical x axis; series' x values are indices into
  /// it (0, 1, ...) and the ticks show these labels.
  std::vector<std::string> x_categories;
  std::vector<Bar> bars;    ///< when not empty: a bar chart (x is the bars' order; series are ignored)
  std::vector<Reference> references;
  bool legend_outside = false;  ///< the legend right of the plot area, not over its top-left corner
};

/// Round tick values spanning [lo, hi] (lo < hi): about `target` of them on a
/// linear axis (steps of 1, 2 or 5 times a power of ten), the powers of ten on a log axis.
std::vector<double> ticks(double lo, double hi, bool log, int target = 5);

/// A tick value as short text: "0.5", "20", "1.5k", "2M", "1e-05".
std::string tick_label(double v);

/// Draws the chart into the canvas rectangle (x, y, w, h) in pixels: frame,
/// grid, ticks, axis labels, the data and a legend in the top-left corner.
/// A chart with no data draws its frame and a "no data" note.
void draw_chart(Canvas& canvas, const ChartDef& def, double x, double y, double w, double h);

/// Writes the canvas as `stem`.svg and `stem`.png; throws std::runtime_error
/// naming the file when one cannot be written.
void write_plot(const Canvas& canvas, const std::string& stem);

}  // namespace autodrone::draw
