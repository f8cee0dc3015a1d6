#pragma once
// The metrics report of a run as JSON.
#include "autodrone/sim/world.hpp"

#include <nlohmann/json.hpp>

namespace autodrone::server {

/// The report: scenario, sim and wall time, fleet and planner metrics, per
/// order metrics, and which expectations failed.
nlohmann::json make_report(const sim::World& world, double wall_s, const std::vector<std::string>& failed);

}  // namespace autodrone::server
