// autodrone-server: runs a scenario and streams it over DDS (docs/dds.md), or
// headless with --no-dds. Orders and commands from clients are applied
// between steps. Exit 0 if the scenario's expect: holds, 1 if not, 2 on bad
// input or a DDS failure.
#include "dds_bridge.hpp"
#include "report.hpp"

#include <CLI/CLI.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <iostream>
#include <limits>
#include <optional>
#include <thread>

namespace sim = autodrone::sim;
namespace server = autodrone::server;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_signalled{false};
extern "C" void on_signal(int) { g_signalled = true; }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Pacing: sim time follows wall time at `speed` from the last anchor.
struct Pace {
  double speed = 1;  // 0 = as fast as possible
  Clock::time_point wall0 = Clock::now();
  double sim0 = 0;
  void anchor(double sim_now) { wall0 = Clock::now(); sim0 = sim_now; }
  Clock::time_point due(double sim_now) const {
    return wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((sim_now - sim0) / speed));
  }
};

// The real-time factor over the last second of wall time.
struct RateMeter {
  std::deque<std::pair<double, double>> samples;  // (wall, sim)
  double update(double wall, double sim_now) {
    samples.emplace_back(wall, sim_now);
    while (samples.size() > 2 && wall - samples[1].first >= 1.0) samples.pop_front();
    const double dw = wall - samples.front().first;
    return dw > 0 ? (sim_now - samples.front().second) / dw : 0.0;
  }
};

const char* const kCommands = "pause, resume, step, speed, stop, add_obstacle, remove_obstacle";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AutoDrone simulation server"};
  std::string scenario_path, report_path, events_path;
  bool no_dds = false, fast = false, until_done = false, quiet = false, start_paused = false;
  double speed = 1.0, rate = 10.0;
  int domain = 0;
  std::optional<std::uint64_t> seed;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_flag("--no-dds", no_dds, "run headless, without DDS");
  app.add_option("--domain", domain, "DDS domain id (0..232)")->check(CLI::Range(0, 232));
  app.add_option("--rate", rate, "DroneState rate, Hz of sim time (at most this often per wall second)")->check(CLI::Range(0.01, 1000.0));
  auto* fast_opt = app.add_flag("--fast", fast, "run as fast as possible (no real-time pacing)");
  app.add_option("--speed", speed, "real-time factor to pace at")->check(CLI::Range(1e-3, 1e6))->excludes(fast_opt);
  app.add_flag("--paused", start_paused, "start paused (a resume or step command starts it)");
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
  if (no_dds && start_paused) {
    std::cerr << "autodrone-server: --paused needs DDS (a resume command ends the pause)\n";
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
  if (!report_path.empty() && !std::ofstream(report_path, std::ios::app)) {
    std::cerr << "autodrone-server: " << report_path << ": cannot write\n";
    return 2;
  }
  sim::World world(def);
  std::optional<server::DdsBridge> bridge;
  try {
    if (!no_dds) bridge.emplace(static_cast<dds_domainid_t>(domain), world, rate);
  } catch (const std::exception& e) {
    std::cerr << "autodrone-server: DDS: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const bool tty = isatty(STDERR_FILENO) && !quiet;
  const auto t0 = Clock::now();
  auto last_progress = t0;
  double last_status_wall = -1e300;
  server::RunState run;
  run.speed = fast ? 0 : speed;
  run.paused = start_paused;
  Pace pace;
  pace.speed = run.speed;
  RateMeter meter;
  std::int64_t step_budget = 0;  // steps to run while paused
  struct Answer {
    bool accepted = false;
    std::string reason, subject;
  };
  std::map<std::pair<std::string, std::uint64_t>, Answer> answered;  // the last 100 000 replies
  std::deque<std::pair<std::string, std::uint64_t>> answered_order;
  Answer replied;
  std::function<void(bool, const std::string&, const std::string&)> answer;
  bool stop_requested = false;
  // The stop's request and whether its reply went out while every client's
  // reply reader was matched (else the server lingers for the client's repeat).
  std::pair<std::string, std::uint64_t> stop_key;
  bool stop_heard = false;
  auto done = [&] { return until_done ? world.finished() : world.time() >= def.end_time; };

  try {
    if (bridge) {
      bridge->publish_world_if_changed();
      bridge->publish_changed_plans();
    }
    while (!g_signalled && !stop_requested && !done()) {
      bool status_changed = false;
      if (bridge) {
        for (server::Request& r : bridge->take_requests()) {
          status_changed = true;
          // A client repeats a request until it hears the reply: answer a
          // repeat with the first reply, and apply every request once.
          const auto key = std::make_pair(r.client_id, r.request_id);
          if (auto seen = answered.find(key); seen != answered.end()) {
            bridge->reply(r, seen->second.accepted, seen->second.reason, seen->second.subject);
            continue;
          }
          replied = {};
          answer = [&](bool accepted, const std::string& reason, const std::string& subject) {
            bridge->reply(r, accepted, reason, subject);
            replied = {accepted, reason, subject};
            answered[key] = replied;
            answered_order.push_back(key);
            if (answered_order.size() > 100000) { answered.erase(answered_order.front()); answered_order.pop_front(); }
          };
          if (!r.malformed.empty()) { answer(false, r.malformed, r.is_order ? r.order.id : r.command); continue; }
          if (r.is_order) {
            const sim::SubmitResult res = world.submit(r.order);
            answer(res.accepted, res.reason, r.order.id);
            continue;
          }
          std::string why;
          if (r.command == "pause") {
            run.paused = true;
            step_budget = 0;
          } else if (r.command == "resume") {
            run.paused = false;
            step_budget = 0;
            pace.anchor(world.time());
          } else if (r.command == "step") {
            if (r.steps < 1 || r.steps > 100000000) why = "steps must be 1..100000000";
            else if (!run.paused) why = "step needs a paused simulation (send pause first)";
            else step_budget += r.steps;
          } else if (r.command == "speed") {
            if (!std::isfinite(r.value) || r.value < 0 || r.value > 1e6) why = "speed must be a number in 0..1e6 (0 = as fast as possible)";
            else { run.speed = pace.speed = r.value; pace.anchor(world.time()); }
          } else if (r.command == "stop") {
            stop_requested = true;
            stop_key = key;
          } else if (r.command == "add_obstacle" || r.command == "remove_obstacle") {
            const bool add = r.command == "add_obstacle";
            if (r.polygon.points.size() < 3) why = "polygon needs at least 3 points";
            else if (add && !(std::isfinite(r.polygon.height_m) && r.polygon.height_m > 0)) why = "height_m must be a finite number > 0";
            else {
              if (!add) r.polygon.height_m = 1;
              const sim::SubmitResult res = world.change_area(r.polygon, add, "by client " + r.client_id);
              why = res.reason;
              if (res.accepted) bridge->publish_world_if_changed();
            }
          } else {
            why = "unknown command '" + r.command + "' (one of: " + kCommands + ")";
          }
          answer(why.empty(), why, r.command);
        }
      }
      if (stop_requested) {
        stop_heard = !bridge || bridge->replies_reach_every_client();
        break;
      }
      const bool can_step = !run.paused || step_budget > 0;
      if (can_step) {
        const auto due = pace.due(world.time());
        if (run.speed > 0 && !run.paused && due > Clock::now()) {
          // Ahead of the wall clock: wait, but wake for requests.
          if (bridge) bridge->wait_for_requests(std::clamp<Clock::duration>(due - Clock::now(), Clock::duration::zero(), std::chrono::milliseconds(20)));
          else std::this_thread::sleep_until(due);
          if (due > Clock::now()) continue;
        }
        world.step();
        if (step_budget > 0 && --step_budget == 0) status_changed = true;
        for (const sim::Event& e : world.step_events())
          if (events) events << sim::to_json_line(e) << '\n';
        if (bridge) bridge->after_step(seconds_since(t0));
      } else if (bridge) {
        bridge->after_step(seconds_since(t0));  // keeps state flowing to late joiners while paused
        bridge->wait_for_requests(std::chrono::milliseconds(20));
      }
      const double wall = seconds_since(t0);
      if (bridge) {
        bridge->flush_events();
        run.real_time_factor = meter.update(wall, world.time());
        if (status_changed || wall - last_status_wall >= 1.0) {
          if (wall - last_status_wall >= 1.0) bridge->publish_changed_plans();
          bridge->publish_status(run);
          last_status_wall = wall;
        }
      }
      if (tty && Clock::now() - last_progress > std::chrono::milliseconds(250)) {
        last_progress = Clock::now();
        const sim::Metrics m = world.metrics();
        std::fprintf(stderr, "\r  t=%8.1f s  x%.1f%s  delivered %d/%d  rejected %d  collisions %d   ", world.time(), wall > 0 ? world.time() / wall : 0.0,
                     run.paused ? " (paused)" : "", m.delivered, m.orders, m.rejected, m.collisions);
      }
    }
  } catch (const autodrone::dds::Error& e) {
    std::cerr << "\nautodrone-server: DDS: " << e.what() << "\n";
    return 2;
  }
  const double wall = seconds_since(t0);
  if (tty) std::fprintf(stderr, "\n");
  run.finished = true;
  // A stop's reply written before the server saw the client's reply reader
  // is lost, and the client repeats its request after a second: stay up to
  // answer the repeat (at most 5 s; new requests are turned away).
  if (bridge && stop_requested && !stop_heard) {
    try {
      const auto until = Clock::now() + std::chrono::seconds(5);
      while (!stop_heard && !g_signalled && Clock::now() < until) {
        bridge->wait_for_requests(std::chrono::milliseconds(20));
        for (const server::Request& r : bridge->take_requests()) {
          const auto key = std::make_pair(r.client_id, r.request_id);
          if (auto seen = answered.find(key); seen != answered.end()) {
            const bool reaches = bridge->replies_reach_every_client();
            bridge->reply(r, seen->second.accepted, seen->second.reason, seen->second.subject);
            if (key == stop_key && reaches) stop_heard = true;
          } else {
            bridge->reply(r, false, "the server is stopping", r.is_order ? r.order.id : r.command);
          }
        }
      }
    } catch (const autodrone::dds::Error& e) {
      std::cerr << "\nautodrone-server: DDS: " << e.what() << "\n";
    }
  }
  if (bridge) {
    try {
      bridge->shutdown(run);
    } catch (const autodrone::dds::Error& e) {
      std::cerr << "autodrone-server: DDS shutdown: " << e.what() << "\n";
    }
  }
  const sim::Metrics m = world.metrics();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  sim::RunFigures figures{wall > 0 ? m.sim_time / wall : 0.0, static_cast<double>(usage.ru_maxrss) / 1024.0};
  // The real-time factor is a condition on fast-time runs only: a paced run is as fast as it was asked to be.
  if (run.speed > 0) figures.real_time_factor = std::numeric_limits<double>::infinity();
  const auto failed = sim::check_expectations(def.expect, m, &figures);
  const nlohmann::json report = server::make_report(world, wall, failed);
  if (!report_path.empty()) {
    std::ofstream out(report_path);
    if (!out) { std::cerr << "autodrone-server: " << report_path << ": cannot write\n"; return 2; }
    out << report.dump(2) << "\n";
  }
  std::printf("%s: sim %.1f s, wall %.2f s (x%.0f), delivered %d/%d, rejected %d, collisions %d, separation losses %d, planner p99 %.0f us%s\n",
              def.name.c_str(), m.sim_time, wall, wall > 0 ? m.sim_time / wall : 0.0, m.delivered, m.orders, m.rejected, m.collisions,
              m.separation_losses, m.planner_us_p99, g_signalled ? " (interrupted)" : stop_requested ? " (stopped by a client)" : "");
  for (const std::string& f : failed) std::printf("expect failed: %s\n", f.c_str());
  return failed.empty() ? 0 : 1;
}
