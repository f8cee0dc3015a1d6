#pragma once
// Room: metrics. The accounting, independent of the avoidance: contacts and
// losses of separation counted as they happen, deliveries and journeys
// recorded, the O(1) counters and the final report's full copy.

#include "state.hpp"

namespace autodrone::sim {

/// Counts and logs the contacts physics began in the last step.
void count_collisions(State& st, const std::vector<Contact>& contacts);

/// The 3D accounting, independent of the avoidance, over every airborne drone
/// in every phase (z > 0). Counts and logs what began since the last step (a
/// pair counts once while it lasts):
/// - a loss of separation between two drones: horizontally closer than twice
///   the radius plus the clearance while vertically closer than
///   vertical_separation;
/// - a loss of separation from an obstacle (a building or a moving obstacle):
///   below its top and within its footprint plus the radius plus the clearance
///   (less 5 cm: the drift of Box2D's single-precision positions from a path
///   that runs exactly at the clearance);
/// - a collision that physics cannot see: Box2D sees drones cruising or
///   hovering in the plane, each on its layer, and counts their contacts
///   (count_collisions); a drone in a vertical phase, or two drones on
///   different layers, collide here when their discs overlap (drones also
///   within twice the radius vertically) or a disc overlaps a footprint below its top.
void check_conflicts(const ScenarioDef& sc, State& st);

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
