#pragma once
// The picture of a run: the map with obstacles shaded by height, the moving
// obstacles where they were last seen, the bases, every drone's flown track
// (coloured by drone, or by the way it flies: out to its order or home), the
// stops, deliveries, rejections, and any collision, loss of separation or
// failure, with a header of the run's figures and a legend.
// Built from plain data, so the server, autodrone-render and tests fill it
// from whatever they read (the world, an event log, a recording).
#include "autodrone/draw/canvas.hpp"

#include <string>
#include <vector>

namespace autodrone::draw {

/// The static map: width x height cells of cell_m metres, row 0 at the bottom;
/// heights[y * width + x] is 0 for a free cell, else the obstacle's height in
/// metres (anything >= 1e8 is drawn as a wall of unknown height).
struct MapLayer {
  int width = 0, height = 0;
  double cell_m = 1;
  std::vector<float> heights;
};

struct TrackPoint {
  double x = 0, y = 0;     ///< metres
  bool returning = false;  ///< on the way home (drawn in the "home" colour when coloured by phase)
};

/// One drone's flown path, in time order.
struct Track {
  int drone = 0;
  std::vector<TrackPoint> points;
};

enum class MarkKind { base, stop, delivery, rejection, collision, separation_loss, failure };

/// Something that happened at a place.
struct Mark {
  MarkKind kind = MarkKind::stop;
  double x = 0, y = 0;  ///< metres
  std::string label;    ///< drawn beside bases only
};

/// A moving obstacle's box where it was last seen (centre and size, metres).
struct MoverBox {
  double x = 0, y = 0, width = 0, depth = 0;
};

enum class ColourBy { drone, phase };

struct RunPicture {
  std::string title;     ///< the scenario's name
  std::string figures;   ///< one line under the title (delivered, collisions, ...)
  MapLayer map;
  std::vector<Track> tracks;
  std::vector<Mark> marks;
  std::vector<MoverBox> movers;
  ColourBy colour_by = ColourBy::drone;
  int max_pixels = 1200;  ///< the map's longest side in pixels (64..8192)
};

/// Draws the run. Throws std::invalid_argument for a map with no cells or
/// heights of the wrong size.
Canvas draw_run(const RunPicture& run);

/// How many of each mark kind the picture holds (for captions and tests).
int count_marks(const RunPicture& run, MarkKind kind);

}  // namespace autodrone::draw
