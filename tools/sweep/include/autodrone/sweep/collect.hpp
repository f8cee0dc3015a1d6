#pragma once
// Collecting a sweep: every report into one table, a summary per parameter
// point (mean and spread across seeds) and plots of a metric against a parameter.
#include "autodrone/sweep/plan.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace autodrone::sweep {

/// One row of runs.csv.
struct RunRow {
  std::string name;
  std::vector<std::string> values;              ///< per parameter
  std::uint64_t seed = 0;
  RunState state = RunState::pending;
  std::string exit;
  std::vector<std::optional<double>> metrics;   ///< per plan metric; empty when the report lacks it
};

/// Mean and spread of one metric over a parameter point's seeds.
struct Spread {
  int n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;    ///< sd: the sample standard deviation (0 for one run)
};

/// One row of summary.csv: a point of the parameter product.
struct PointRow {
  std::vector<std::string> values;
  int runs = 0;                                 ///< with a whole report
  std::vector<Spread> metrics;
};

struct Collection {
  std::vector<RunRow> runs;
  std::vector<PointRow> points;  ///< in the plan's order
};

/// Reads every run's report (a missing or cut one leaves its metrics empty).
Collection collect(const std::filesystem::path& dir, const Plan& plan);

/// Writes DIR/runs.csv and DIR/summary.csv (RFC 4180 quoting). Throws naming a file it cannot write.
void write_tables(const std::filesystem::path& dir, const Plan& plan, const Collection& c);

/// Draws `metric` against parameter `by` (a line per combination of the other
/// parameters, mean with ±1 sd bars) as DIR/STEM.svg and .png; returns STEM.
/// A parameter whose values are all numbers gets a numeric axis, else categorical.
/// Throws std::runtime_error for an unknown metric or parameter.
std::string plot(const std::filesystem::path& dir, const Plan& plan, const Collection& c, const std::string& metric, const std::string& by);

/// Reads one report field by its dotted path ("delivered", "planner.us_p99").
std::optional<double> report_metric(const nlohmann::json& report, const std::string& metric);

}  // namespace autodrone::sweep
