// The journal's cost: microseconds a request record takes to write with each
// sync policy (fdatasync before the reply, or left to the OS), and how fast a
// resume replays a run (the city at fast time, with its marks).
//   autodrone-bench-journal [--records N] [--dir DIR] [--scenario FILE]
#include "journal.hpp"
#include "resume.hpp"

#include "autodrone/sim/world.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

namespace server = autodrone::server;
namespace sim = autodrone::sim;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  CLI::App app{"The order journal's cost"};
  int records = 2000;
  std::string dir = "build/bench", scenario = "scenarios/delivery/city.yaml";
  double replay_until = 3600;
  app.add_option("--records", records, "request records per policy")->check(CLI::Range(10, 1000000));
  app.add_option("--dir", dir, "where the journal files are written (its file system is what is measured)");
  app.add_option("--scenario", scenario, "the scenario whose run is journaled and replayed");
  app.add_option("--until", replay_until, "sim seconds of the run to journal and replay")->check(CLI::Range(1.0, 1e7));
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(dir);
  server::Request r;
  r.client_id = "bench", r.is_order = true, r.order.destination = {120.5, 340.25}, r.order.payload = 0.8;
  std::printf("journal: %d order records a policy, in %s\n", records, dir.c_str());
  for (const auto& [name, sync] : {std::pair{"always (fdatasync before the reply)", server::JournalSync::always}, std::pair{"none (left to the OS)", server::JournalSync::none}}) {
    const std::filesystem::path file = std::filesystem::path(dir) / "journal-bench.jsonl";
    server::JournalWriter w(file, {"bench.yaml", 0, 1}, sync);
    std::vector<double> us;
    for (int i = 0; i < records; ++i) {
      r.request_id = static_cast<std::uint64_t>(i);
      r.order.id = "o" + std::to_string(i);
      const auto t0 = Clock::now();
      w.request(static_cast<std::uint64_t>(i), r);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    std::sort(us.begin(), us.end());
    std::printf("  sync %-36s median %8.1f us, p99 %8.1f us a record (%.0f requests/s at most)\n", name, us[us.size() / 2], us[us.size() * 99 / 100],
                1e6 / us[us.size() / 2]);
  }
  // A journaled run of the scenario, then its replay.
  sim::ScenarioDef def;
  std::unique_ptr<sim::World> live;
  try {
    def = sim::load_scenario(scenario);
    live = std::make_unique<sim::World>(def);  // may refuse what only a world can judge
  } catch (const sim::ScenarioError& e) {
    std::fprintf(stderr, "autodrone-bench-journal: %s\n", e.what());
    return 2;
  }
  const std::filesystem::path file = std::filesystem::path(dir) / "journal-bench-run.jsonl";
  double live_s = 0;
  std::uint64_t steps = 0;
  {
    sim::World& world = *live;
    server::JournalWriter w(file, {scenario, server::file_crc(scenario), def.seed}, server::JournalSync::none);
    std::uint64_t events = 0;
    const auto t0 = Clock::now();
    auto last = t0;
    while (world.time() < replay_until && !world.finished()) {
      world.step();
      events += world.step_events().size();
      const bool tick = Clock::now() - last >= std::chrono::seconds(1);
      if (tick || !world.step_events().empty()) w.mark(world.steps(), world.time(), events, tick ? world.state_hash() : 0);
      if (tick) last = Clock::now();
    }
    live_s = std::chrono::duration<double>(Clock::now() - t0).count();
    steps = world.steps();
  }
  sim::World resumed(def);
  server::RunState run;
  server::Pace pace;
  server::Controls controls{run, pace};
  const auto t0 = Clock::now();
  const server::Journal j = server::read_journal(file);
  const server::Replayed rep = server::replay_journal(resumed, controls, j, [](std::span<const sim::Event>) {});
  const double replay_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("resume: %s to t = %.0f s (%llu steps, %zu marks, %.1f MB of journal): the journaled run took %.2f s, its replay %.2f s (%.0fx real time; %llu marks checked)\n",
              scenario.c_str(), resumed.time(), static_cast<unsigned long long>(steps), j.records.size(),
              static_cast<double>(std::filesystem::file_size(file)) / 1e6, live_s, replay_s, resumed.time() / replay_s,
              static_cast<unsigned long long>(rep.marks_checked));
  return 0;
}
