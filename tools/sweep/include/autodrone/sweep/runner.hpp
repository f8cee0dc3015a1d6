#pragma once
// Running a sweep's runs: as local processes on all cores, or as one Slurm
// job array (sbatch, squeue; nothing else of Slurm's).
#include "autodrone/sweep/plan.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace autodrone::sweep {

/// Runs one run to its end in a child process (autodrone-server, headless,
/// fast time, output into its log) and writes its exit file. Returns its status.
RunStatus run_one(const std::filesystem::path& dir, const Plan& plan, std::size_t index);

/// Indices of the runs still to do: every run, or with `resume` those whose
/// report is not whole.
std::vector<std::size_t> runs_to_do(const std::filesystem::path& dir, const Plan& plan, bool resume);

struct LocalDef {
  int jobs = 0;            ///< processes at once; 0: one a core
  bool progress = true;    ///< a progress bar (on a terminal) or a line a run (otherwise), on stderr
};

/// Runs `todo` with up to `jobs` at once. A run that fails or crashes is
/// recorded (exit file and log) and the others go on. Returns the number
/// that failed. SIGINT/SIGTERM stop the running ones and return early.
int run_local(const std::filesystem::path& dir, const Plan& plan, const std::vector<std::size_t>& todo, const LocalDef& def);

struct SlurmDef {
  std::string partition, time;            ///< sbatch --partition, --time (empty: the cluster's defaults)
  int max_parallel = 0;                   ///< the array's %N throttle (0: none)
  std::vector<std::string> sbatch_args;   ///< passed through to sbatch as they are
  bool wait = true;                       ///< wait for the array to end (polling squeue)
  double poll_s = 2;                      ///< seconds between polls
  std::filesystem::path sweep_binary;     ///< this program, absolute: each task runs `autodrone-sweep task DIR INDEX`
};

/// Submits `todo` as one job array and, with `wait`, waits for it, showing
/// progress. Returns the job id. Throws std::runtime_error with sbatch's own
/// message when the submission fails.
std::string submit_slurm(const std::filesystem::path& dir, const Plan& plan, const std::vector<std::size_t>& todo, const SlurmDef& def);

/// Waits for a submitted array to leave the queue, showing progress.
void wait_slurm(const std::filesystem::path& dir, const Plan& plan, const std::string& job_id, double poll_s, bool progress);

/// The job's state in the queue ("RUNNING 2, PENDING 5"), empty when it is not in it.
std::string slurm_queue_state(const std::string& job_id);

}  // namespace autodrone::sweep
