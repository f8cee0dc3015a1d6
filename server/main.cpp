// autodrone-server: runs a scenario. Until the DDS server lands (issue 4) it
// runs headless only (--no-dds). Exit 0 if the scenario's expect: holds, 1 if
// not, 2 on bad input.
#include "report.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

namespace sim = autodrone::sim;

int main(int argc, char** argv) {
  CLI::App app{"AutoDrone simulation server"};
  std::string scenario_path, report_path, events_path;
  bool no_dds = false, fast = false, until_done = false, quiet = false;
  double speed = 1.0;
  std::optional<std::uint64_t> seed;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_flag("--no-dds", no_dds, "run headless, without DDS");
  app.add_flag("--fast", fast, "run as fast as possible (no real-time pacing)");
  app.add_option("--speed", speed, "real-time factor to pace at (ignored with --fast)")->check(CLI::PositiveNumber);
  app.add_flag("--until-done", until_done, "stop when every order is settled (else at the scenario's end_time)");
  app.add_option("--report", report_path, "write the metrics report (JSON) here");
  app.add_option("--events", events_path, "write the event log (JSON lines) here");
  app.add_option("--seed", seed, "override the scenario's seed");
  app.add_flag("--quiet", quiet, "no progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!no_dds) {
    std::cerr << "autodrone-server: this build streams no DDS yet (issue 4); run with --no-dds\n";
    return 2;
  }
  sim::ScenarioDef def;
  try {
    def = sim::load_scenario(scenario_path);
    if (seed) def.seed = *seed;
  } catch (const std::exception& e) {
    std::cerr << "autodrone-server: " << e.what() << "\n";
    return 2;
  }
  std::ofstream events;
  if (!events_path.empty()) {
    events.open(events_path);
    if (!events) { std::cerr << "autodrone-server: " << events_path << ": cannot write\n"; return 2; }
  }
  sim::World world(def);
  const bool tty = isatty(STDERR_FILENO) && !quiet;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  const double dt = 1.0 / def.step_hz;
  while (!(until_done ? world.finished() : world.time() >= def.end_time)) {
    world.step();
    for (const sim::Event& e : world.step_events())
      if (events) events << sim::to_json_line(e) << '\n';
    const auto now = std::chrono::steady_clock::now();
    if (!fast) {
      const auto due = t0 + std::chrono::duration<double>(world.time() / speed);
      if (due > now) std::this_thread::sleep_until(due);
    }
    if (tty && now - last_progress > std::chrono::milliseconds(250)) {
      last_progress = now;
      const sim::Metrics m = world.metrics();
      const double wall = std::chrono::duration<double>(now - t0).count();
      std::fprintf(stderr, "\r  t=%8.1f s  x%.1f  delivered %d/%d  rejected %d  collisions %d   ", world.time(), wall > 0 ? world.time() / wall : 0.0,
                   m.delivered, m.orders, m.rejected, m.collisions);
    }
    (void)dt;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (tty) std::fprintf(stderr, "\n");
  const sim::Metrics m = world.metrics();
  const auto failed = sim::check_expectations(def.expect, m);
  const nlohmann::json report = autodrone::server::make_report(world, wall, failed);
  if (!report_path.empty()) {
    std::ofstream out(report_path);
    if (!out) { std::cerr << "autodrone-server: " << report_path << ": cannot write\n"; return 2; }
    out << report.dump(2) << "\n";
  }
  std::printf("%s: sim %.1f s, wall %.2f s (x%.0f), delivered %d/%d, rejected %d, collisions %d, separation losses %d, planner p99 %.0f us\n",
              def.name.c_str(), m.sim_time, wall, wall > 0 ? m.sim_time / wall : 0.0, m.delivered, m.orders, m.rejected, m.collisions,
              m.separation_losses, m.planner_us_p99);
  for (const std::string& f : failed) std::printf("expect failed: %s\n", f.c_str());
  return failed.empty() ? 0 : 1;
}
