#include "resume.hpp"

#include <string>

namespace autodrone::server {

Replayed replay_journal(sim::World& world, Controls& controls, const Journal& journal,
                        const std::function<void(std::span<const sim::Event>)>& on_step) {
  Replayed out;
  auto step_to = [&](std::uint64_t step) {
    while (world.steps() < step) {
      world.step();
      // A paused run took its steps from its budget, as the live loop does.
      if (controls.run.paused && controls.step_budget > 0) --controls.step_budget;
      out.events += world.step_events().size();
      on_step(world.step_events());
    }
  };
  for (const JournalRecord& r : journal.records) {
    step_to(r.step);
    switch (r.kind) {
      case JournalRecord::Kind::request: {
        const std::string why = apply_request(world, controls, r.request);
        ++out.requests;
        if (r.request.is_order) ++out.orders, out.accepted_orders += why.empty();
        out.answers.emplace_back(r.request, why);
        break;
      }
      case JournalRecord::Kind::mark:
        if (out.events != r.events || (r.hash != 0 && world.state_hash() != r.hash))
          throw JournalError("the replay disagrees with the journal at step " + std::to_string(r.step) + " (t = " + std::to_string(r.sim_time) +
                             " s): " + std::to_string(out.events) + " events against " + std::to_string(r.events) +
                             (r.hash != 0 && world.state_hash() != r.hash ? ", another state hash" : "") +
                             "; was the scenario or the server changed since?");
        ++out.marks_checked;
        break;
      case JournalRecord::Kind::resumed: break;
    }
  }
  out.step_budget = controls.step_budget;
  out.stop = controls.stop;
  controls.stop = false;  // a stop ended that process; the resumed run goes on
  return out;
}

}  // namespace autodrone::server
