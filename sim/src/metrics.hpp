#pragma once
// Room: metrics. The accounting, independent of the avoidance: contacts and
// losses of separation counted as they happen, deliveries and journeys
// recorded, the O(1) counters and the final report's full copy.

#include "state.hpp"

namespace autodrone::sim {

/// Counts and logs the contacts physics began in the last step.
void count_collisions(State& st, const std::vector<Contact>& contacts);

/// Counts and logs every pair of airborne drones on one layer that came closer
/// than twice their radius plus the clearance since the last step (a pair
/// counts once while it stays too close).
void check_separation(const ScenarioDef& sc, State& st);

/// Records a completed journey with its ratio to the optimum with full
/// knowledge of the static world (the best layer's shortest path).
JourneyMetrics record_journey(const ScenarioDef& sc, State& st, const Drone& d, const Vec2& from, const Vec2& to);

/// The drone's order is delivered now: its metrics, the journey, the event.
void record_delivery(const ScenarioDef& sc, State& st, Drone& d);

/// The counters as of now (pending, rates and p99 derived), O(1).
Counters current_counters(const State& st);

/// The full metrics of the run so far.
Metrics full_metrics(const State& st);

}  // namespace autodrone::sim
