#pragma once
// Resuming a run from its journal: the scenario is run again from its start in
// fast time with every journaled request applied before the step it was
// applied before, up to the last step the journal reached. The simulation is
// deterministic, so this is the state the crashed server had at that step,
// with every accepted order in it (delivered, in flight or waiting).
#include "journal.hpp"
#include "session.hpp"

#include "autodrone/sim/world.hpp"

#include <functional>
#include <span>
#include <utility>
#include <vector>

namespace autodrone::server {

struct Replayed {
  std::uint64_t requests = 0, orders = 0, accepted_orders = 0;
  std::uint64_t events = 0;   ///< emitted during the replay
  std::uint64_t marks_checked = 0;
  std::int64_t step_budget = 0;  ///< steps a paused run still had to take
  bool stop = false;             ///< the journal holds a stop command
  std::vector<std::pair<Request, std::string>> answers;  ///< each request with why it was refused (empty: accepted)
};

/// Replays `journal` into `world`, a new world of the journal's scenario and
/// seed; `controls` take the commands' effects (pause, speed). Each step's
/// events go to `on_step` (the event log). Every mark is checked: the events
/// emitted so far and, where it has one, the state hash must be the journal's,
/// else JournalError (the scenario, the binary or the world's determinism
/// changed; the state would not be the one the clients saw).
Replayed replay_journal(sim::World& world, Controls& controls, const Journal& journal,
                        const std::function<void(std::span<const sim::Event>)>& on_step);

}  // namespace autodrone::server
