// Memory per drone with `memory: drone` on a 1024 x 1024 map: the same world
// flown by a few drones and by many, each run in its own process, its peak
// resident memory read from the kernel. The difference per added drone is what
// a drone's memory costs (target: at most 16 MB). Prints figures and a CSV.
#include "autodrone/sim/world.hpp"

#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace sim = autodrone::sim;
namespace ap = autodrone::planner;

namespace {

// 1024 x 1024 cells of 1 m: blocks of 8 x 8 cells, 15 % of them built, every
// fourth row and column of blocks kept free as streets.
sim::ScenarioDef world(int drones, double sim_seconds, bool fleet_memory) {
  sim::ScenarioDef s;
  s.name = "memory-" + std::to_string(drones);
  constexpr int n = 1024;
  s.map = ap::Grid(n, n, 1.0);
  std::mt19937_64 rng(7);
  for (int by = 0; by < n / 8; ++by)
    for (int bx = 0; bx < n / 8; ++bx) {
      const bool built = static_cast<double>(rng() >> 11) * 0x1.0p-53 < 0.15 && bx % 4 != 0 && by % 4 != 0;
      if (!built) continue;
      for (int y = by * 8; y < by * 8 + 8; ++y)
        for (int x = bx * 8; x < bx * 8 + 8; ++x) s.map.set(x, y, true, 100);
    }
  s.bases.push_back({"sw", {2, 2}, drones / 2});
  s.bases.push_back({"ne", {1022, 1022}, drones - drones / 2});
  s.drone.radius = 0.3;
  s.clearance = 0.3;
  s.drone.battery_wh = 3000;
  s.layers = {30};
  s.perception_radius = 60;
  s.perception_time = 2;
  s.fleet_memory = fleet_memory;
  s.seed = 3;
  s.end_time = sim_seconds;
  s.order_stream.count = drones * 4;
  s.order_stream.rate_per_hour = s.order_stream.count * 3600.0 / (0.5 * sim_seconds);
  return s;
}

// Peak resident memory of this process, MB (VmHWM).
double peak_mb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

struct Figure {
  int drones = 0;
  bool fleet = false;
  double peak_mb = 0, wall_s = 0, flown_km = 0;
  int delivered = 0;
};

// Runs one world in a child process (so that each peak is its own) and reads its figures from a pipe.
Figure run_in_child(int drones, double sim_seconds, bool fleet) {
  int fd[2];
  if (pipe(fd) != 0) { std::perror("pipe"); std::exit(1); }
  const pid_t pid = fork();
  if (pid < 0) { std::perror("fork"); std::exit(1); }
  if (pid == 0) {
    close(fd[0]);
    const auto t0 = std::chrono::steady_clock::now();
    sim::World w(world(drones, sim_seconds, fleet));
    while (!w.finished()) w.step();
    Figure f{drones, fleet, peak_mb(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0, w.metrics().delivered};
    for (const sim::OrderMetrics& o : w.metrics().per_order) f.flown_km += o.distance_m / 1000;
    const ssize_t wrote = write(fd[1], &f, sizeof f);
    _exit(wrote == static_cast<ssize_t>(sizeof f) ? 0 : 1);
  }
  close(fd[1]);
  Figure f;
  const ssize_t got = read(fd[0], &f, sizeof f);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof f) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "the run with %d drones failed\n", drones);
    std::exit(1);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AutoDrone memory bench: peak memory against drones with memory: drone on a 1024 x 1024 map"};
  std::string out_dir = "build/bench";
  double sim_seconds = 1800;
  std::vector<int> counts{4, 36};
  app.add_option("--out", out_dir, "directory for memory.csv");
  app.add_option("--seconds", sim_seconds, "simulated seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--drones", counts, "fleet sizes (the first and last give the cost per drone)")->expected(2, 16);
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(out_dir);
  std::ofstream csv(out_dir + "/memory.csv");
  csv << "drones,memory,peak_mb,wall_s,delivered,flown_km\n";
  std::vector<Figure> drone_runs;
  for (int n : counts) {
    for (bool fleet : {false, true}) {
      std::fprintf(stderr, "running %d drones, memory: %s ...\n", n, fleet ? "fleet" : "drone");
      const Figure f = run_in_child(n, sim_seconds, fleet);
      std::printf("%3d drones  memory: %-5s  peak %7.1f MB  wall %6.1f s  delivered %4d  flown %7.1f km\n", n, fleet ? "fleet" : "drone", f.peak_mb,
                  f.wall_s, f.delivered, f.flown_km);
      csv << n << "," << (fleet ? "fleet" : "drone") << "," << f.peak_mb << "," << f.wall_s << "," << f.delivered << "," << f.flown_km << "\n";
      if (!fleet) drone_runs.push_back(f);
    }
  }
  const Figure &a = drone_runs.front(), &b = drone_runs.back();
  const double per_drone = (b.peak_mb - a.peak_mb) / (b.drones - a.drones);
  std::printf("memory: drone costs %.2f MB a drone (from %d to %d drones; target: at most 16 MB)\n", per_drone, a.drones, b.drones);
  return 0;
}
