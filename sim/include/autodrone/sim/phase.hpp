#pragma once
// The flight phases of a drone: the one list. The IDL's Phase enum, the DDS
// clients' names and DroneState's per-phase counts are checked against it at
// compile time (server/phase_check.cpp).

#include <array>
#include <string_view>

namespace autodrone::sim {

// X(name): in the order of the IDL's enum Phase.
// takeoff, descend, climb, land and change_layer are vertical: z moves at the
// climb or descent rate, and the body is out of Box2D's plane.
#define AUTODRONE_SIM_PHASES(X) \
  X(idle) X(charging) X(takeoff) X(perceive) X(cruise) X(descend) X(deliver) X(climb) X(land) X(failed) X(change_layer)

enum class Phase {
#define AUTODRONE_SIM_PHASE_ENUM(name) name,
  AUTODRONE_SIM_PHASES(AUTODRONE_SIM_PHASE_ENUM)
#undef AUTODRONE_SIM_PHASE_ENUM
};

/// Every phase's name, indexed by the phase's value.
inline constexpr std::array kPhaseNames{
#define AUTODRONE_SIM_PHASE_NAME(name) std::string_view(#name),
    AUTODRONE_SIM_PHASES(AUTODRONE_SIM_PHASE_NAME)
#undef AUTODRONE_SIM_PHASE_NAME
};
/// How many phases there are.
inline constexpr int kPhaseCount = static_cast<int>(kPhaseNames.size());
static_assert(static_cast<int>(Phase::change_layer) + 1 == kPhaseCount);

/// Whether the phase moves the drone vertically (its z changes, its body is out of the plane).
constexpr bool vertical(Phase p) {
  return p == Phase::takeoff || p == Phase::descend || p == Phase::climb || p == Phase::land || p == Phase::change_layer;
}

/// The phase's name ("idle", "cruise", ...); "?" for a value outside the list.
constexpr const char* to_string(Phase p) {
  const auto i = static_cast<unsigned>(p);
  return i < kPhaseNames.size() ? kPhaseNames[i].data() : "?";
}

}  // namespace autodrone::sim
