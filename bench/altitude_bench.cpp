// The paper's 3D methods side by side: each scenario flown with every
// layer_choice (fewest_cells: the paper's heuristic; shortest: every layer
// planned, the shortest taken; planes: the rotated planes pivoted at the
// source), the same seed and orders. Prints, per scenario and method, what was
// delivered, the mean flight time and energy per delivered order, the greedy
// ratio's p95, the changes of altitude at stops, the planner's p99 and the
// run's wall time; writes the rows as CSV.
#include "autodrone/sim/world.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace sim = autodrone::sim;

namespace {

struct Row {
  std::string scenario, method;
  int orders = 0, delivered = 0, collisions = 0, losses = 0, failures = 0;
  double flight_s = 0, energy_wh = 0, greedy_p95 = 0, planner_p99_us = 0, wall_s = 0;
  int altitude_changes = 0, no_plane = 0;
};

Row run(const sim::ScenarioDef& base, sim::LayerChoice choice, const char* name) {
  sim::ScenarioDef sc = base;
  sc.layer_choice = choice;
  sim::World w(sc);
  Row r;
  r.scenario = sc.name;
  r.method = name;
  const auto t0 = std::chrono::steady_clock::now();
  while (!w.finished()) {
    w.step();
    for (const sim::Event& e : w.step_events()) {
      if (e.type == sim::EventType::altitude_changed) ++r.altitude_changes;
      if (e.type == sim::EventType::replanned && e.detail.rfind("no plane holds", 0) == 0) ++r.no_plane;
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sim::Metrics m = w.metrics();
  r.orders = m.orders;
  r.delivered = m.delivered;
  r.collisions = m.collisions;
  r.losses = m.separation_losses;
  r.failures = m.failures;
  r.greedy_p95 = m.greedy_ratio_p95;
  r.planner_p99_us = m.planner_us_p99;
  int n = 0;
  for (const sim::OrderMetrics& o : m.per_order)
    if (o.delivered) { r.flight_s += o.flight_s; r.energy_wh += o.energy_wh; ++n; }
  if (n > 0) { r.flight_s /= n; r.energy_wh /= n; }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The paper's 3D methods (layer choices) flown side by side on the same scenarios"};
  std::vector<std::string> files{AUTODRONE_SCENARIOS_DIR "/delivery/towers.yaml", AUTODRONE_SCENARIOS_DIR "/delivery/rooftops.yaml",
                                 AUTODRONE_SCENARIOS_DIR "/delivery/small-city.yaml"};
  std::string csv;
  app.add_option("--scenario", files, "scenario files (default: towers, rooftops, small-city)");
  app.add_option("--csv", csv, "also write the rows here");
  CLI11_PARSE(app, argc, argv);
  const std::pair<sim::LayerChoice, const char*> methods[] = {
      {sim::LayerChoice::fewest_cells, "fewest_cells"}, {sim::LayerChoice::shortest, "shortest"}, {sim::LayerChoice::planes, "planes"}};
  std::vector<Row> rows;
  std::printf("%-12s %-13s %9s %9s %9s %7s %8s %8s %9s %8s %6s\n", "scenario", "method", "delivered", "flight_s", "energy_Wh", "greedy95",
              "alt_chg", "no_plane", "coll/loss", "plan_p99", "wall_s");
  for (const std::string& f : files) {
    sim::ScenarioDef sc;
    try {
      sc = sim::load_scenario(f);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "autodrone-bench-altitude: %s\n", e.what());
      return 1;
    }
    for (const auto& [choice, name] : methods) {
      std::fprintf(stderr, "  %s with %s ...\n", sc.name.c_str(), name);
      Row r;
      try {
        r = run(sc, choice, name);
      } catch (const sim::ScenarioError& e) {  // what only the world can judge (an order stream with no room)
        std::fprintf(stderr, "autodrone-bench-altitude: %s\n", e.what());
        return 1;
      }
      std::printf("%-12s %-13s %4d/%-4d %9.1f %9.2f %8.3f %7d %8d %5d/%-3d %6.0fus %6.1f\n", r.scenario.c_str(), r.method.c_str(), r.delivered,
                  r.orders, r.flight_s, r.energy_wh, r.greedy_p95, r.altitude_changes, r.no_plane, r.collisions, r.losses, r.planner_p99_us, r.wall_s);
      std::fflush(stdout);
      rows.push_back(r);
    }
  }
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "scenario,method,orders,delivered,flight_s,energy_wh,greedy_p95,altitude_changes,no_plane,collisions,separation_losses,failures,planner_p99_us,wall_s\n";
    for (const Row& r : rows)
      out << r.scenario << ',' << r.method << ',' << r.orders << ',' << r.delivered << ',' << r.flight_s << ',' << r.energy_wh << ',' << r.greedy_p95
          << ',' << r.altitude_changes << ',' << r.no_plane << ',' << r.collisions << ',' << r.losses << ',' << r.failures << ',' << r.planner_p99_us
          << ',' << r.wall_s << '\n';
    if (!out) {
      std::fprintf(stderr, "autodrone-bench-altitude: cannot write %s\n", csv.c_str());
      return 1;
    }
  }
  return 0;
}
