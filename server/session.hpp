#pragma once
// A run's session with its clients: the reply ledger (a repeated request gets
// the first reply, and every request is applied once), the command switch
// (pause, resume, step, speed, stop, add/remove obstacle), orders handed to
// the world, and the stop with its linger for a lost reply.

#include "dds_bridge.hpp"
#include "journal.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>

namespace autodrone::server {

/// Pacing: sim time follows wall time at `speed` from the last anchor.
struct Pace {
  using Clock = std::chrono::steady_clock;
  double speed = 1;  ///< 0 = as fast as possible
  Clock::time_point wall0 = Clock::now();
  double sim0 = 0;
  /// Restarts the pacing from sim time `sim_now` (s) at the current wall time.
  void anchor(double sim_now) { wall0 = Clock::now(); sim0 = sim_now; }
  /// The wall time at which sim time `sim_now` is due.
  Clock::time_point due(double sim_now) const {
    return wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((sim_now - sim0) / speed));
  }
};

/// The real-time factor over the last second of wall time.
struct RateMeter {
  std::deque<std::pair<double, double>> samples;  // (wall s, sim s)
  /// Adds a sample; returns sim seconds per wall second over the last second.
  double update(double wall, double sim_now) {
    samples.emplace_back(wall, sim_now);
    while (samples.size() > 2 && wall - samples[1].first >= 1.0) samples.pop_front();
    const double dw = wall - samples.front().first;
    return dw > 0 ? (sim_now - samples.front().second) / dw : 0.0;
  }
};

/// What a request changes outside the world: the loop's run state and pacing,
/// the steps a paused run still has to take, and whether a stop was asked.
struct Controls {
  RunState& run;
  Pace& pace;
  std::int64_t step_budget = 0;
  bool stop = false;
};

/// Applies a request: an order to the world, a command to the controls (and
/// an area change to the world). Returns why it is refused, or empty. The
/// one place a request takes effect, live and when a journal is replayed.
std::string apply_request(sim::World& world, Controls& controls, const Request& r);

class Session {
 public:
  /// A session over `world` and `bridge` (both outlive it); `run` and `pace`
  /// are the loop's, changed by commands. With a journal, every new request
  /// is journaled before it is applied and answered; one that cannot be
  /// journaled is refused with the reason.
  Session(sim::World& world, DdsBridge& bridge, RunState& run, Pace& pace, JournalWriter* journal = nullptr)
      : world_(world), bridge_(bridge), run_(run), pace_(pace), journal_(journal), controls_{run, pace} {}

  /// After a resume: the answers given before the crash (a client repeating a
  /// request whose reply it lost gets the same one) and a paused run's steps to go.
  void restore(const std::vector<std::pair<Request, std::string>>& answers, std::int64_t step_budget);

  /// Takes every pending request and answers it; true if any came (the status changed).
  bool handle_requests();
  /// A client asked the run to stop.
  bool stop_requested() const { return stop_requested_; }
  /// Whether the simulation may take a step now (running, or paused with steps to go).
  bool may_step() const { return !run_.paused || controls_.step_budget > 0; }
  /// A step was taken; true when it used the last of a paused run's step budget.
  bool stepped();
  /// After a stop whose reply went out before the server had matched every
  /// client's reply reader: stays up (at most 5 s, or until `interrupted`
  /// turns true) to answer the client's repeat, turning new requests away.
  void linger_after_stop(const std::atomic<bool>& interrupted);

 private:
  struct Answer {
    bool accepted = false;
    std::string reason, subject;
  };
  using Key = std::pair<std::string, std::uint64_t>;  // (client, request)
  void answer(const Request& r, const Key& key, bool accepted, const std::string& reason, const std::string& subject);
  void remember(const Key& key, const Answer& a);

  sim::World& world_;
  DdsBridge& bridge_;
  RunState& run_;
  Pace& pace_;
  JournalWriter* journal_;
  Controls controls_;
  std::map<Key, Answer> answered_;  // the last 100 000 replies
  std::deque<Key> answered_order_;
  bool stop_requested_ = false;
  Key stop_key_;
  bool stop_heard_ = true;  // the stop's reply reached every client that can send requests
};

}  // namespace autodrone::server
