#include "report.hpp"

namespace autodrone::server {

nlohmann::json make_report(const sim::World& world, double wall_s, const std::vector<std::string>& failed) {
  const sim::Metrics m = world.metrics();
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
      {"on_time_rate", m.on_time_rate},
      {"greedy_ratio_mean", m.greedy_ratio_mean},
      {"greedy_ratio_max", m.greedy_ratio_max},
      {"replans_by_reason", m.replans_by_reason},
      {"layer_choices", layers},
      {"planner", {{"calls", m.planner_calls}, {"us_p50", m.planner_us_p50}, {"us_p99", m.planner_us_p99}}},
      {"expect_failed", failed},
      {"per_order", orders},
      {"journeys", journeys},
  };
}

}  // namespace autodrone::server
