#pragma once
// The end of a run: its metrics report as JSON, the expectations judged (or
// not, for a run ended early), and the one-line summary.
#include "autodrone/sim/world.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace autodrone::server {

/// How a run ended.
struct RunEnd {
  double wall_s = 0;        ///< wall-clock seconds of the run
  double peak_memory_mb = 0;
  bool paced = false;       ///< paced at a speed (the real-time factor is then no condition)
  std::string interrupted;  ///< why it ended before the scenario's end ("a signal", "a stop command"), or empty
};

/// The report: scenario, sim and wall time, fleet and planner metrics, per
/// order metrics, which expectations failed, and whether the run was
/// interrupted (its expectations are then not judged).
nlohmann::json make_report(const sim::World& world, const sim::Metrics& m, const RunEnd& end, const std::vector<std::string>& failed);

/// The expectations that failed: none for an interrupted run (it did not reach the scenario's end).
std::vector<std::string> judge(const sim::World& world, const sim::Metrics& m, const RunEnd& end);

/// The progress line of a running server (from the O(1) counters).
std::string progress_line(const sim::Counters& c, double wall_s, bool paused);

/// The summary line printed at the end of a run.
std::string summary_line(const sim::World& world, const sim::Metrics& m, const RunEnd& end);

}  // namespace autodrone::server
