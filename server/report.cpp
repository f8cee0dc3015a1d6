#include "report.hpp"

#include <cstdio>
#include <limits>

namespace autodrone::server {

std::vector<std::string> judge(const sim::World& world, const sim::Metrics& m, const RunEnd& end) {
  if (!end.interrupted.empty()) return {};
  sim::RunFigures figures{end.wall_s > 0 ? m.sim_time / end.wall_s : 0.0, end.peak_memory_mb};
  // The real-time factor is a condition on fast-time runs only: a paced run is as fast as it was asked to be.
  if (end.paced) figures.real_time_factor = std::numeric_limits<double>::infinity();
  return sim::check_expectations(world.scenario().expect, m, &figures);
}

std::string progress_line(const sim::Counters& c, double wall_s, bool paused) {
  char line[200];
  std::snprintf(line, sizeof line, "  t=%8.1f s  x%.1f%s  delivered %d/%d  rejected %d  collisions %d   ", c.sim_time, wall_s > 0 ? c.sim_time / wall_s : 0.0,
                paused ? " (paused)" : "", c.delivered, c.orders, c.rejected, c.collisions);
  return line;
}

std::string summary_line(const sim::World& world, const sim::Metrics& m, const RunEnd& end) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: sim %.1f s, wall %.2f s (x%.0f), delivered %d/%d, rejected %d, collisions %d, separation losses %d, planner p99 %.0f us%s%s%s",
                world.scenario().name.c_str(), m.sim_time, end.wall_s, end.wall_s > 0 ? m.sim_time / end.wall_s : 0.0, m.delivered, m.orders, m.rejected,
                m.collisions, m.separation_losses, m.planner_us_p99, end.interrupted.empty() ? "" : " (interrupted by ",
                end.interrupted.c_str(), end.interrupted.empty() ? "" : ": expect not judged)");
  return line;
}

nlohmann::json make_report(const sim::World& world, const sim::Metrics& m, const RunEnd& end, const std::vector<std::string>& failed) {
  const double wall_s = end.wall_s;
  nlohmann::json orders = nlohmann::json::array();
  for (const sim::OrderMetrics& o : m.per_order) {
    nlohmann::json j{{"id", o.id}, {"delivered", o.delivered}, {"rejected", o.rejected}};
    if (o.rejected) j["reason"] = o.reason;
    if (o.delivered)
      j.update({{"wait_s", o.wait_s}, {"flight_s", o.flight_s}, {"distance_m", o.distance_m}, {"energy_wh", o.energy_wh}, {"stops", o.stops},
                {"replans", o.replans}, {"greedy_ratio", o.greedy_ratio}, {"on_time", o.on_time}});
    orders.push_back(j);
  }
  nlohmann::json journeys = nlohmann::json::array();
  for (const sim::JourneyMetrics& j : m.journeys)
    journeys.push_back({{"drone", j.drone}, {"order", j.order}, {"outbound", j.outbound}, {"stops", j.stops}, {"replans", j.replans},
                        {"flown_m", j.flown_m}, {"optimum_m", j.optimum_m}, {"greedy_ratio", j.greedy_ratio}});
  nlohmann::json layers = nlohmann::json::array();
  for (std::size_t k = 0; k < m.layer_choices.size(); ++k)
    layers.push_back({{"altitude_m", world.scenario().layers[k]}, {"legs", m.layer_choices[k]}});
  return {
      {"scenario", world.scenario().name},
      {"seed", world.scenario().seed},
      {"sim_time_s", m.sim_time},
      {"steps", m.steps},
      {"wall_time_s", wall_s},
      {"real_time_factor", wall_s > 0 ? m.sim_time / wall_s : 0.0},
      {"orders", m.orders},
      {"delivered", m.delivered},
      {"rejected", m.rejected},
      {"pending", m.pending},
      {"collisions", m.collisions},
      {"separation_losses", m.separation_losses},
      {"failures", m.failures},
      {"injected_failures", m.injected_failures},
      {"deliveries_per_hour", m.deliveries_per_hour},
      {"utilisation", m.utilisation},
      {"energy_wh", m.energy_wh},
      {"energy_wh_per_delivery", m.delivered > 0 ? m.energy_wh / m.delivered : 0.0},
      {"on_time_rate", m.on_time_rate},
      {"greedy_ratio_mean", m.greedy_ratio_mean},
      {"greedy_ratio_max", m.greedy_ratio_max},
      {"greedy_ratio_p50", m.greedy_ratio_p50},
      {"greedy_ratio_p95", m.greedy_ratio_p95},
      {"replans_by_reason", m.replans_by_reason},
      {"layer_choices", layers},
      {"planner", {{"calls", m.planner_calls}, {"us_p50", m.planner_us_p50}, {"us_p99", m.planner_us_p99}}},
      {"expect_failed", failed},
      {"interrupted", end.interrupted.empty() ? nlohmann::json(nullptr) : nlohmann::json(end.interrupted)},
      {"expect_judged", end.interrupted.empty()},
      {"peak_memory_mb", end.peak_memory_mb},
      {"per_order", orders},
      {"journeys", journeys},
  };
}

}  // namespace autodrone::server
