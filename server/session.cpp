#include "session.hpp"

#include <cmath>
#include <cstdio>

namespace autodrone::server {
namespace {

const char* const kCommands = "pause, resume, step, speed, stop, add_obstacle, remove_obstacle";

}  // namespace

void Session::remember(const Key& key, const Answer& a) {
  answered_[key] = a;
  answered_order_.push_back(key);
  if (answered_order_.size() > 100000) {
    answered_.erase(answered_order_.front());
    answered_order_.pop_front();
  }
}

void Session::answer(const Request& r, const Key& key, bool accepted, const std::string& reason, const std::string& subject) {
  bridge_.reply(r, accepted, reason, subject);
  remember(key, {accepted, reason, subject});
}

void Session::restore(const std::vector<std::pair<Request, std::string>>& answers, std::int64_t step_budget) {
  for (const auto& [r, why] : answers) remember({r.client_id, r.request_id}, {why.empty(), why, r.is_order ? r.order.id : r.command});
  controls_.step_budget = step_budget;
}

std::string apply_request(sim::World& world, Controls& c, const Request& r) {
  // Orders and areas are checked by the world; the commands' own arguments here.
  if (r.client_id.empty()) return "client_id is empty";
  // 0 is what a sample that left the field out carries (a shorter type, say).
  if (r.request_id == 0) return "request_id must be 1 or more (number a client's requests from 1)";
  if (r.is_order) {
    const sim::SubmitResult res = world.submit(r.order);
    return res.accepted ? std::string() : res.reason;
  }
  if (r.command == "pause") {
    c.run.paused = true;
    c.step_budget = 0;
  } else if (r.command == "resume") {
    c.run.paused = false;
    c.step_budget = 0;
    c.pace.anchor(world.time());
  } else if (r.command == "step") {
    if (r.steps < 1 || r.steps > 100000000) return "steps must be 1..100000000";
    if (!c.run.paused) return "step needs a paused simulation (send pause first)";
    c.step_budget += r.steps;
  } else if (r.command == "speed") {
    if (!std::isfinite(r.value) || r.value < 0 || r.value > 1e6) return "speed must be a number in 0..1e6 (0 = as fast as possible)";
    c.run.speed = c.pace.speed = r.value;
    c.pace.anchor(world.time());
  } else if (r.command == "stop") {
    c.stop = true;
  } else if (r.command == "add_obstacle" || r.command == "remove_obstacle") {
    const bool add = r.command == "add_obstacle";
    const sim::SubmitResult res = world.change_area(r.polygon, add, "by client " + r.client_id);
    if (!res.accepted) return res.reason;
  } else {
    return "unknown command '" + r.command + "' (one of: " + kCommands + ")";
  }
  return {};
}

bool Session::handle_requests() {
  bool any = false;
  for (Request& r : bridge_.take_requests()) {
    any = true;
    const Key key(r.client_id, r.request_id);
    const std::string subject = r.is_order ? r.order.id : r.command;
    if (auto seen = answered_.find(key); seen != answered_.end()) {
      bridge_.reply(r, seen->second.accepted, seen->second.reason, seen->second.subject);
      continue;
    }
    if (journal_) {
      // Journaled before it takes effect and before the reply: an accepted
      // request survives a crash. Refused when the journal cannot hold it.
      try {
        journal_->request(world_.steps(), r);
      } catch (const JournalError& e) {
        std::fprintf(stderr, "autodrone-server: journal: %s\n", e.what());
        answer(r, key, false, std::string("the journal cannot be written (") + e.what() + "): nothing was changed", subject);
        continue;
      }
    }
    const bool was_stopping = stop_requested_;
    const std::uint64_t map_version = world_.map_version();
    const std::string why = apply_request(world_, controls_, r);
    if (controls_.stop && !stop_requested_) stop_requested_ = true, stop_key_ = key;
    if (world_.map_version() != map_version) bridge_.publish_world_if_changed();
    answer(r, key, why.empty(), why, subject);
    // A stop's reply written before the server matched the client's reply reader is lost.
    if (stop_requested_ && !was_stopping) stop_heard_ = bridge_.replies_reach_every_client();
  }
  return any;
}

bool Session::stepped() { return controls_.step_budget > 0 && --controls_.step_budget == 0; }

void Session::linger_after_stop(const std::atomic<bool>& interrupted) {
  if (!stop_requested_ || stop_heard_) return;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!stop_heard_ && !interrupted && std::chrono::steady_clock::now() < until) {
    bridge_.wait_for_requests(std::chrono::milliseconds(20));
    for (const Request& r : bridge_.take_requests()) {
      const Key key(r.client_id, r.request_id);
      if (auto seen = answered_.find(key); seen != answered_.end()) {
        const bool reaches = bridge_.replies_reach_every_client();
        bridge_.reply(r, seen->second.accepted, seen->second.reason, seen->second.subject);
        if (key == stop_key_ && reaches) stop_heard_ = true;
      } else {
        bridge_.reply(r, false, "the server is stopping", r.is_order ? r.order.id : r.command);
      }
    }
  }
}

}  // namespace autodrone::server
