#pragma once
// A sweep: a base scenario, parameters to vary (any scenario key by its
// path), seeds and the metrics to collect. Its runs are the product of the
// parameters' values and the seeds; each is a complete scenario file.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace autodrone::sweep {

/// A bad sweep file or a run it would make: "file:line:column: field: reason".
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One varied scenario key.
struct Parameter {
  std::string path;                 ///< "bases[0].drones", "layers", "drone.cruise_speed"
  std::vector<std::string> values;  ///< each as YAML flow text: "10", "[30, 60, 90]", "fewest_cells"
  int line = 0, column = 0;         ///< of the key in the sweep file (1-based)
};

/// The report fields a sweep can collect (numbers in every report; docs/scenarios.md).
const std::vector<std::string>& known_metrics();

struct SweepDef {
  std::filesystem::path file;          ///< the sweep file
  std::filesystem::path base;          ///< the base scenario (resolved against the sweep file's folder)
  std::vector<Parameter> vary;         ///< in the file's order
  std::vector<std::uint64_t> seeds;    ///< empty: the base scenario's own seed, once
  std::vector<std::string> metrics;    ///< from known_metrics(); default: delivered, on_time_rate, real_time_factor, energy_wh
};

/// Reads and checks a sweep file (not the runs it makes: see make_runs).
/// Throws SweepError naming the file, line, column and field.
SweepDef load_sweep(const std::filesystem::path& file);

/// Parses sweep text; `source` names it in errors, `dir` resolves `base:`.
SweepDef parse_sweep(const std::string& text, const std::string& source, const std::filesystem::path& dir);

/// One run: a point of the parameter product and a seed.
struct RunDef {
  std::string name;                 ///< its file stem, made of its parameters and seed
  std::vector<std::string> values;  ///< one per SweepDef::vary entry
  std::uint64_t seed = 0;
  std::string scenario;             ///< the complete scenario file's text
};

/// Expands the sweep into its runs, the last parameter varying fastest and
/// the seed innermost. Every value is first tried alone on the base (an
/// error names the sweep file's line of that parameter), then every run is
/// checked as the server would load it from `runs_dir` (file paths in the
/// scenario are rewritten relative to it). Nothing is written; throws
/// SweepError on the first bad value or run.
std::vector<RunDef> make_runs(const SweepDef& sweep, const std::filesystem::path& runs_dir);

/// A run's name from its parameters and seed: "bases0.drones=10_layers=30-60_seed=1";
/// only [A-Za-z0-9._=+-] appear, and a name longer than 150 characters ends in a hash instead.
std::string run_name(const std::vector<Parameter>& vary, const std::vector<std::string>& values, std::uint64_t seed);

}  // namespace autodrone::sweep
