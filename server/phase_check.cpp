// The phase list lives in the simulation (autodrone/sim/phase.hpp); the IDL's
// Phase enum, the clients' names and Status.drones_by_phase are checked
// against it here, at compile time, in the one place that sees both sides.
#include "autodrone/dds/topics.hpp"
#include "autodrone/sim/phase.hpp"

#include <type_traits>

namespace autodrone::server {
namespace {

using sim::Phase;

constexpr bool same(Phase p, autodrone_msg_Phase q) { return static_cast<int>(p) == static_cast<int>(q); }

static_assert(same(Phase::idle, autodrone_msg_IDLE) && same(Phase::charging, autodrone_msg_CHARGING) &&
                  same(Phase::takeoff, autodrone_msg_TAKEOFF) && same(Phase::perceive, autodrone_msg_PERCEIVE) &&
                  same(Phase::cruise, autodrone_msg_CRUISE) && same(Phase::descend, autodrone_msg_DESCEND) &&
                  same(Phase::deliver, autodrone_msg_DELIVER) && same(Phase::climb, autodrone_msg_CLIMB) && same(Phase::land, autodrone_msg_LAND) &&
                  same(Phase::failed, autodrone_msg_FAILED) && same(Phase::change_layer, autodrone_msg_CHANGE_LAYER),
              "the IDL's Phase enum must list the simulation's phases in the same order");
static_assert(sim::kPhaseCount == static_cast<int>(autodrone_msg_CHANGE_LAYER) + 1, "the IDL's Phase enum must have as many values as the simulation has phases");
static_assert(sim::kPhaseCount == std::extent_v<decltype(autodrone_msg_Status::drones_by_phase)>,
              "Status.drones_by_phase must have one count per phase");
static_assert(sim::kPhaseNames.size() == dds::kPhaseNames.size(), "the clients' phase names must be as many as the simulation's phases");

constexpr bool names_match() {
  for (std::size_t i = 0; i < sim::kPhaseNames.size(); ++i)
    if (sim::kPhaseNames[i] != dds::kPhaseNames[i]) return false;
  return true;
}
static_assert(names_match(), "the clients' phase names must spell the simulation's phases");

}  // namespace
}  // namespace autodrone::server
