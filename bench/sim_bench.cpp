// Drones versus real-time factor: a 2 km x 2 km map at 2 m with 20 % obstacles
// (buildings 10-120 m tall), 3 layers, 20 moving obstacles, a base per 10 drones, orders
// keeping the fleet busy, planning included. Prints figures, writes CSV and
// an SVG plot.
#include "autodrone/sim/world.hpp"

#include <CLI/CLI.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace sim = autodrone::sim;
namespace ap = autodrone::planner;

namespace {

sim::ScenarioDef city(int drones, double sim_seconds, std::uint64_t seed) {
  sim::ScenarioDef s;
  s.name = "bench-" + std::to_string(drones);
  const double size = 2000, cell = 2;
  s.map = ap::Grid::from_polygons(size, size, cell, {});
  std::mt19937_64 rng(seed);
  auto uni = [&](double a, double b) { return a + (b - a) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  while (static_cast<double>(s.map.blocked_count()) < 0.2 * s.map.width() * s.map.height()) {
    const double x = uni(0, size), y = uni(0, size), w = uni(10, 60), h = uni(10, 60);
    s.map.add_polygon({{{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, uni(10, 120)});
  }
  // One base (one launch pad) per 10 drones, on a grid over the map.
  const int nbases = std::max(1, drones / 10), side = static_cast<int>(std::ceil(std::sqrt(nbases)));
  for (int b = 0; b < nbases; ++b) {
    const double sx = size / side, sy = size / side;
    for (int tries = 0; tries < 10000; ++tries) {
      const sim::Vec2 p((b % side + 0.5) * sx + uni(-0.4, 0.4) * sx, (b / side + 0.5) * sy + uni(-0.4, 0.4) * sy);
      const int cx = static_cast<int>(p.x() / cell), cy = static_cast<int>(p.y() / cell);
      bool clear = true;
      for (int dy = -6; dy <= 6 && clear; ++dy)
        for (int dx = -6; dx <= 6 && clear; ++dx) clear = !s.map.blocked(cx + dx, cy + dy);
      if (clear) { s.bases.push_back({"base" + std::to_string(b), p, drones / nbases + (b < drones % nbases ? 1 : 0)}); break; }
    }
  }
  for (int m = 0; m < 20; ++m) {
    const sim::Vec2 a(uni(100, size - 100), uni(100, size - 100));
    s.moving.push_back({"crane" + std::to_string(m), 4, 16, 150, {a, a + sim::Vec2(uni(-60, 60), uni(-60, 60))}, 1.5, false});
  }
  s.layers = {30, 60, 90};
  s.perception_radius = 80;
  s.perception_time = 2;
  s.clearance = 1.5;
  s.fleet_memory = true;
  s.seed = seed;
  s.end_time = sim_seconds;
  // About one order per drone per 6 minutes, released over the run.
  s.order_stream.count = std::max(10, static_cast<int>(drones * sim_seconds / 360));
  s.order_stream.rate_per_hour = s.order_stream.count * 3600.0 / sim_seconds;
  s.drone.battery_wh = 400;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AutoDrone simulation benchmark: drones versus real-time factor"};
  std::string out_dir = "build/bench";
  std::vector<int> counts{10, 100, 1000, 10000};
  double seconds = 300;
  app.add_option("--out", out_dir, "directory for CSV and SVG");
  app.add_option("--drones", counts, "fleet sizes");
  app.add_option("--seconds", seconds, "simulated seconds per run")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(out_dir);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::ofstream csv(out_dir + "/sim.csv");
  csv << "drones,sim_s,wall_s,real_time_factor,steps,delivered,orders,collisions,separation_losses,planner_calls,planner_p99_us,peak_rss_mb\n";
  std::vector<std::pair<double, double>> points;
  for (int n : counts) {
    const auto t_build = std::chrono::steady_clock::now();
    sim::World world(city(n, seconds, 17));
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count();
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    while (world.time() < seconds) {
      world.step();
      const auto now = std::chrono::steady_clock::now();
      if (now - last > std::chrono::seconds(5)) {
        last = now;
        std::fprintf(stderr, "  %d drones: t = %.0f / %.0f s\n", n, world.time(), seconds);
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const sim::Metrics m = world.metrics();
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const double rtf = m.sim_time / wall;
    points.push_back({n, rtf});
    std::printf("%6d drones: %6.0f s simulated in %7.2f s wall = %8.1fx real time (world built in %.2f s); delivered %d of %d, collisions %d, "
                "separation losses %d, planner calls %llu (p99 %.0f us), peak RSS %ld MB\n",
                n, m.sim_time, wall, rtf, build_s, m.delivered, m.orders, m.collisions, m.separation_losses,
                static_cast<unsigned long long>(m.planner_calls), m.planner_us_p99, u.ru_maxrss / 1024);
    csv << n << "," << m.sim_time << "," << wall << "," << rtf << "," << m.steps << "," << m.delivered << "," << m.orders << "," << m.collisions << ","
        << m.separation_losses << "," << m.planner_calls << "," << m.planner_us_p99 << "," << u.ru_maxrss / 1024 << "\n";
  }
  // Log-log plot of the real-time factor against the fleet size.
  std::ostringstream os;
  const double W = 560, H = 360, L = 60, B = 50;
  auto X = [&](double n) { return L + (W - L - 20) * (std::log10(n) - 1) / 3; };
  auto Y = [&](double r) { return H - B - (H - B - 20) * (std::log10(std::max(r, 0.1)) + 1) / 6; };
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int e = -1; e <= 5; ++e)
    os << "<line x1=\"" << L << "\" x2=\"" << W - 20 << "\" y1=\"" << Y(std::pow(10, e)) << "\" y2=\"" << Y(std::pow(10, e)) << "\" stroke=\"#ddd\"/>"
       << "<text x=\"" << L - 6 << "\" y=\"" << Y(std::pow(10, e)) + 4 << "\" text-anchor=\"end\">" << std::pow(10, e) << "x</text>\n";
  for (int e = 1; e <= 4; ++e)
    os << "<text x=\"" << X(std::pow(10, e)) << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << std::pow(10, e) << "</text>\n";
  os << "<line x1=\"" << L << "\" x2=\"" << W - 20 << "\" y1=\"" << Y(1) << "\" y2=\"" << Y(1) << "\" stroke=\"#999\" stroke-dasharray=\"4,3\"/>\n";
  os << "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"";
  for (auto [n, r] : points) os << X(n) << "," << Y(r) << " ";
  os << "\"/>\n";
  for (auto [n, r] : points) os << "<circle cx=\"" << X(n) << "\" cy=\"" << Y(r) << "\" r=\"4\" fill=\"#1f77b4\"/>\n";
  os << "<text x=\"" << W / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">drones (2 km x 2 km, 20 % obstacles, planning included)</text>\n"
     << "<text x=\"14\" y=\"" << H / 2 << "\" transform=\"rotate(-90 14 " << H / 2 << ")\" text-anchor=\"middle\">real-time factor</text>\n</svg>\n";
  std::ofstream(out_dir + "/sim.svg") << os.str();
  std::printf("wrote %s/{sim.csv,sim.svg}\n", out_dir.c_str());
  return 0;
}
