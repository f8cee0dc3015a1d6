#pragma once
// Room: fleet. The order book (the random stream, checks, release), the
// dispatcher, the bases' pads and chargers, and the scenario's timed events.

#include "state.hpp"

#include <optional>

namespace autodrone::sim {

/// Draws the scenario's order stream into the order book (a Poisson stream;
/// destinations uniform over the points a drone can hover over: free, and at
/// least its radius plus the clearance, plus one planning cell, from every obstacle).
/// A destination that 1 000 random points miss keeps the last one (its order is
/// then rejected with the reason). Throws ScenarioError naming the file and
/// `order_stream` once more than 9 destinations, and more than 1 in 100 of
/// those drawn, have missed: the map leaves no room for generated orders.
void generate_orders(const ScenarioDef& sc, State& st);

/// The one check of an order: nothing if the fleet can serve it, else the
/// reason. Plans from the bases in range on the top layer's full-knowledge
/// planner. `unreachable` (if given) tells whether the only fault is that no
/// way leads there now.
std::optional<std::string> check_order(const ScenarioDef& sc, State& st, const OrderDef& o, bool* unreachable = nullptr);

/// Whether the scenario's timed events still hold the removal of an obstacle
/// (a closure with a published end): an order it cuts off is held until then.
bool removal_scheduled(const ScenarioDef& sc, const State& st);

/// Re-checks the held orders once the map has changed: reachable ones are
/// resumed, those no scheduled removal can open any more are rejected.
void recheck_held_orders(const ScenarioDef& sc, State& st);

/// The drone's order goes back to the book: a drone gave it up as unreachable
/// as perceived, but its memory can be wrong. Checked against the world as it
/// is: waiting again if reachable (at most twice), held if a scheduled
/// removal may open it, else rejected with `reason`.
void return_assigned(const ScenarioDef& sc, State& st, Drone& d, const std::string& reason);

/// Adds an order to the book, to be released at its release time.
void queue_order(State& st, std::size_t order_index);

/// Releases the orders due now, in book order; one whose check is not still
/// valid (never checked, or the map changed since) is checked and may be rejected.
void release_orders(const ScenarioDef& sc, State& st);

/// The surroundings of a pad, m: a drone arriving there waits for the pad.
double pad_hold_radius(const ScenarioDef& sc);

/// Frees pads whose holder has landed, gone, or failed.
void update_pads(const ScenarioDef& sc, State& st);

/// Assigns waiting orders (by priority, then release, then id) to the nearest
/// idle drone with the battery for the round trip whose base is open and
/// whose pad is free; each base launches one drone at a time.
void dispatch(const ScenarioDef& sc, State& st);

/// The drone's order, if it still has one assigned, is rejected with `reason`.
void reject_assigned(State& st, Drone& d, const std::string& reason);

/// Each base charges at most `chargers` drones at once; the others wait in id order.
void assign_chargers(const ScenarioDef& sc, State& st);

/// Applies the scenario's timed events that are due.
void apply_timed_events(const ScenarioDef& sc, State& st);

}  // namespace autodrone::sim
