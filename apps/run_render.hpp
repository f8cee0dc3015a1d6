#pragma once
// Fills a draw::RunPicture from what a run leaves: the world as it runs (the
// server's --render), an event log beside its scenario, or a recording of the
// DDS topics (autodrone-render). See docs/watching.md for what each source
// knows: the world and a recording give the flown legs; an event log gives the
// drones' positions at their events, and legs are redrawn on the static map.
#include "autodrone/draw/run_picture.hpp"
#include "autodrone/planner/grid.hpp"
#include "autodrone/sim/world.hpp"

#include <nlohmann/json.hpp>

#include <istream>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace autodrone::render {

/// The map as the picture shades it (heights in metres, walls >= 1e8).
draw::MapLayer map_layer(const planner::Grid& grid);

/// One line of the run's figures from its report (the server's JSON report):
/// delivered of ordered, rejected, collisions, separation losses, failures, sim time.
std::string figures_line(const nlohmann::json& report);

namespace detail {
/// What the events say about tracks and marks, folded in event order.
struct EventFolder {
  std::map<int, draw::Track> tracks;
  std::map<int, std::vector<double>> altitudes;  // per track point, m
  std::map<int, bool> returning;
  std::vector<draw::Mark> marks;
  /// One event (its log name, drone or -1, position and altitude in metres).
  void event(const std::string& type, int drone, double x, double y, double z);
  /// Appends a point to a drone's track unless it repeats the last one.
  void point(int drone, double x, double y, double z);
};
}  // namespace detail

/// Builds the picture while the world runs: give it each step's events.
class RunTracer {
 public:
  explicit RunTracer(const sim::World& world);
  /// Folds one step's events in; on a replanned event it reads the drone's new leg from the world.
  void add(const sim::World& world, std::span<const sim::Event> events);
  /// The picture so far, with the moving obstacles where they are now.
  draw::RunPicture picture(const sim::World& world, const std::string& figures) const;

 private:
  detail::EventFolder folder_;
  draw::MapLayer map_;
  std::vector<draw::Mark> bases_;
};

/// The picture of an event log (JSON lines as autodrone-server --events writes
/// them) on the scenario's map. A drone's track runs through its events'
/// positions; where a straight piece would cross the static map at the
/// drone's altitude it is redrawn as the shortest path there. Throws
/// std::runtime_error naming `source` and the line for a line that is not an event.
draw::RunPicture picture_from_events(const sim::ScenarioDef& scenario, std::istream& events, const std::string& source);

/// The picture of a recording (autodrone-record's JSON lines): the map and
/// bases from the World topic, tracks from the DroneState samples, marks from
/// the Event topic, movers from their last ObstacleState. Throws
/// std::runtime_error naming `source` and the line for malformed input, or a
/// recording with no World sample.
draw::RunPicture picture_from_recording(std::istream& recording, const std::string& source);

/// The same from an MCAP recording (autodrone-record FILE.mcap): its
/// /autodrone/... channels. Throws autodrone::mcap::Error for a damaged file.
draw::RunPicture picture_from_mcap(const std::string& path);

/// A recording file in either format, told apart by its first bytes.
draw::RunPicture picture_from_recording_file(const std::string& path);

}  // namespace autodrone::render
