#pragma once
// Room: events. The event log's entries as they happen; a step's list is read
// by callers after the step (Box2D v3 style).

#include "state.hpp"

namespace autodrone::sim {

/// Appends an event at the state's current time to this step's list (a
/// `replanned` one is also counted by its detail, for the report).
void emit(State& st, EventType t, int drone, const std::string& order, const std::string& detail, Vec2 where);

}  // namespace autodrone::sim
