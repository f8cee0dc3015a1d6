#pragma once
// A sweep's output folder and what is in it:
//   DIR/sweep.json            the plan: parameters, metrics, how to run, every run
//   DIR/runs/NAME.yaml        the run's complete scenario
//   DIR/runs/NAME.report.json the server's report (whole once the run ended)
//   DIR/runs/NAME.events.jsonl, NAME.log, NAME.exit (the exit status, written last)
//   DIR/slurm/                the job array's script, job id and Slurm's own logs
//   DIR/runs.csv, DIR/summary.csv, DIR/*.svg|png   from collect
#include "autodrone/sweep/sweep.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace autodrone::sweep {

/// How every run is started (the same locally and in a Slurm task).
struct RunOptions {
  std::filesystem::path server;  ///< autodrone-server, absolute
  bool until_done = true;        ///< stop when every order is settled, not at the scenario's end_time
  bool events = true;            ///< write each run's event log
};

struct Plan {
  std::filesystem::path sweep_file;
  std::vector<std::string> parameters;  ///< the varied paths, in order
  std::vector<std::string> metrics;
  RunOptions options;
  std::vector<RunDef> runs;             ///< scenario text left empty when read back
};

/// Writes DIR/sweep.json and every run's scenario into DIR/runs/. A scenario
/// file that already holds the same text is left as it is (so --resume keeps
/// its outputs); one that differs is replaced and its old outputs removed.
/// Throws std::runtime_error naming a file that cannot be written.
void write_plan(const std::filesystem::path& dir, const Plan& plan);

/// Reads DIR/sweep.json; throws std::runtime_error naming it when missing or bad.
Plan read_plan(const std::filesystem::path& dir);

/// Paths of one run's files.
struct RunFiles {
  std::filesystem::path scenario, report, events, log, exit;
};
RunFiles run_files(const std::filesystem::path& dir, const std::string& name);

enum class RunState {
  pending,        ///< not run yet (or running)
  done,           ///< ended with a whole report, its expect: held
  expect_failed,  ///< ended with a whole report, its expect: did not hold (exit 1)
  failed,         ///< crashed, exited with another code, or left no whole report
};
const char* to_string(RunState s);

struct RunStatus {
  RunState state = RunState::pending;
  std::string exit;      ///< "exit 0", "signal 11", or empty when not ended
  double wall_s = 0;     ///< wall-clock seconds of the run, when ended
};

/// A run's state from its files: its exit file, then whether its report parses whole.
RunStatus run_status(const std::filesystem::path& dir, const std::string& name);

/// True when the report file holds one whole JSON report (a run cut short leaves none).
bool report_is_whole(const std::filesystem::path& report);

/// Writes the exit file (atomically: to a temporary name, then renamed).
void write_exit(const RunFiles& files, const std::string& exit, double wall_s);

}  // namespace autodrone::sweep
