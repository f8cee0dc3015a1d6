// autodrone-sweep: parameter studies (docs/sweeps.md).
//   autodrone-sweep run SWEEP.yaml --out DIR [--jobs N] [--resume] [--slurm ...]
//   autodrone-sweep status DIR
//   autodrone-sweep collect DIR [--metric M --by PARAM]
//   autodrone-sweep task DIR INDEX      (what each Slurm array task runs)
// Exit 0: every run ended with a whole report; 1: some run failed (the others
// went on) or is not done; 2: bad input.
#include "autodrone/sweep/collect.hpp"
#include "autodrone/sweep/runner.hpp"
#include "autodrone/sweep/sweep.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace sw = autodrone::sweep;

namespace {

std::filesystem::path self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : p;
}

// Tables and every metric's plot against the first parameter (or the one asked for).
void collect_all(const std::filesystem::path& dir, const sw::Plan& plan, const std::string& metric, const std::string& by) {
  const sw::Collection c = sw::collect(dir, plan);
  sw::write_tables(dir, plan, c);
  std::printf("%s\n%s\n", (dir / "runs.csv").c_str(), (dir / "summary.csv").c_str());
  const std::string axis = !by.empty() ? by : plan.parameters.empty() ? std::string() : plan.parameters.front();
  for (const std::string& m : plan.metrics)
    if (metric.empty() || m == metric) std::printf("%s.svg (and .png)\n", (dir / sw::plot(dir, plan, c, m, axis)).c_str());
}

int count_not_whole(const std::filesystem::path& dir, const sw::Plan& plan) {
  int n = 0;
  for (const sw::RunDef& r : plan.runs) {
    const sw::RunState s = sw::run_status(dir, r.name).state;
    n += s != sw::RunState::done && s != sw::RunState::expect_failed;
  }
  return n;
}

int show_status(const std::filesystem::path& dir) {
  const sw::Plan plan = sw::read_plan(dir);
  std::map<sw::RunState, int> counts;
  std::vector<std::pair<std::string, sw::RunStatus>> bad;
  for (const sw::RunDef& r : plan.runs) {
    const sw::RunStatus s = sw::run_status(dir, r.name);
    ++counts[s.state];
    if (s.state == sw::RunState::failed) bad.emplace_back(r.name, s);
  }
  std::printf("%s: %zu runs: %d done, %d expect failed, %d failed, %d pending\n", dir.c_str(), plan.runs.size(), counts[sw::RunState::done],
              counts[sw::RunState::expect_failed], counts[sw::RunState::failed], counts[sw::RunState::pending]);
  for (const auto& [name, s] : bad) std::printf("  failed: %s (%s), log %s\n", name.c_str(), s.exit.c_str(), sw::run_files(dir, name).log.c_str());
  std::ifstream job_file(dir / "slurm" / "job_id");
  std::string job;
  if (job_file >> job) {
    const std::string q = sw::slurm_queue_state(job);
    std::printf("slurm job %s: %s\n", job.c_str(), q.empty() ? "not in the queue (ended)" : q.c_str());
  }
  return counts[sw::RunState::done] + counts[sw::RunState::expect_failed] == static_cast<int>(plan.runs.size()) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AutoDrone parameter sweeps: local processes or a Slurm job array"};
  app.require_subcommand(1);
  std::string sweep_file, out_dir, metric, by, server;
  int jobs = 0;
  bool resume = false, slurm = false, no_wait = false, to_end_time = false, no_events = false, quiet = false;
  sw::SlurmDef slurm_def;
  auto* run = app.add_subcommand("run", "expand a sweep file into runs and run them");
  run->add_option("sweep", sweep_file, "the sweep file (YAML)")->required();
  run->add_option("--out", out_dir, "output folder (runs/, sweep.json, runs.csv, summary.csv, plots)")->required();
  run->add_option("--jobs", jobs, "runs at once locally (default: one a core)")->check(CLI::Range(1, 4096));
  run->add_flag("--resume", resume, "skip runs whose report is already whole");
  run->add_option("--server", server, "the autodrone-server to run (default: the one beside this program)");
  run->add_flag("--to-end-time", to_end_time, "run each scenario to its end_time (default: until every order is settled)");
  run->add_flag("--no-events", no_events, "do not keep each run's event log");
  run->add_flag("--quiet", quiet, "no progress");
  auto* slurm_flag = run->add_flag("--slurm", slurm, "submit the runs as one Slurm job array (sbatch) instead of running them here");
  run->add_option("--partition", slurm_def.partition, "sbatch --partition")->needs(slurm_flag);
  run->add_option("--time", slurm_def.time, "sbatch --time, per run (e.g. 00:30:00)")->needs(slurm_flag);
  run->add_option("--max-parallel", slurm_def.max_parallel, "at most this many tasks at once (the array's %N)")->check(CLI::Range(1, 100000))->needs(slurm_flag);
  run->add_option("--sbatch-arg", slurm_def.sbatch_args, "passed to sbatch as it is (repeatable), e.g. --sbatch-arg=--account=fleet")->needs(slurm_flag);
  run->add_flag("--no-wait", no_wait, "return once submitted (autodrone-sweep status DIR tells what is done)")->needs(slurm_flag);
  run->add_option("--poll", slurm_def.poll_s, "seconds between squeue polls while waiting")->check(CLI::Range(0.1, 3600.0))->needs(slurm_flag);
  auto* st = app.add_subcommand("status", "what is done, failed and pending");
  st->add_option("dir", out_dir, "the sweep's output folder")->required();
  auto* col = app.add_subcommand("collect", "runs.csv, summary.csv and a plot of each metric against a parameter");
  col->add_option("dir", out_dir, "the sweep's output folder")->required();
  col->add_option("--metric", metric, "plot only this metric");
  col->add_option("--by", by, "against this parameter (default: the first varied)");
  std::size_t index = 0;
  auto* task = app.add_subcommand("task", "run one run of DIR (what a Slurm array task runs)");
  task->add_option("dir", out_dir, "the sweep's output folder")->required();
  task->add_option("index", index, "the run's index in DIR/sweep.json")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const std::filesystem::path dir = out_dir;
    if (*st) return show_status(dir);
    if (*col) {
      collect_all(dir, sw::read_plan(dir), metric, by);
      return 0;
    }
    if (*task) {
      const sw::Plan plan = sw::read_plan(dir);
      if (index >= plan.runs.size()) { std::cerr << "autodrone-sweep task: index " << index << " >= " << plan.runs.size() << " runs\n"; return 2; }
      const sw::RunStatus s = sw::run_one(dir, plan, index);
      std::printf("%s: %s (%s)\n", plan.runs[index].name.c_str(), sw::to_string(s.state), s.exit.c_str());
      return s.state == sw::RunState::failed ? 1 : 0;
    }
    // run
    const sw::SweepDef def = sw::load_sweep(sweep_file);
    std::filesystem::create_directories(dir / "runs");
    sw::Plan plan;
    plan.sweep_file = std::filesystem::absolute(def.file);
    for (const sw::Parameter& p : def.vary) plan.parameters.push_back(p.path);
    plan.metrics = def.metrics;
    plan.options.server = std::filesystem::absolute(server.empty() ? self_path().parent_path() / "autodrone-server" : std::filesystem::path(server));
    plan.options.until_done = !to_end_time, plan.options.events = !no_events;
    if (access(plan.options.server.c_str(), X_OK) != 0) { std::cerr << "autodrone-sweep: " << plan.options.server.string() << ": not an executable (--server)\n"; return 2; }
    plan.runs = sw::make_runs(def, dir / "runs");
    sw::write_plan(dir, plan);
    const std::vector<std::size_t> todo = sw::runs_to_do(dir, plan, resume);
    std::fprintf(stderr, "autodrone-sweep: %zu runs in %s, %zu to do%s\n", plan.runs.size(), (dir / "runs").c_str(), todo.size(),
                 resume && todo.size() < plan.runs.size() ? " (the others have whole reports)" : "");
    if (slurm) {
      slurm_def.wait = !no_wait;
      slurm_def.sweep_binary = self_path();
      if (todo.empty()) {
        collect_all(dir, plan, "", "");
        return 0;
      }
      const std::string job = sw::submit_slurm(dir, plan, todo, slurm_def);
      std::fprintf(stderr, "autodrone-sweep: slurm job %s\n", job.c_str());
      if (no_wait) return 0;
    } else {
      sw::LocalDef local;
      local.jobs = jobs, local.progress = !quiet;
      sw::run_local(dir, plan, todo, local);
    }
    collect_all(dir, plan, "", "");
    const int not_whole = count_not_whole(dir, plan);
    if (not_whole) std::fprintf(stderr, "autodrone-sweep: %d of %zu runs have no whole report (autodrone-sweep status %s)\n", not_whole, plan.runs.size(), dir.c_str());
    return not_whole ? 1 : 0;
  } catch (const sw::SweepError& e) {
    std::cerr << "autodrone-sweep: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "autodrone-sweep: " << e.what() << "\n";
    return 2;
  }
}
