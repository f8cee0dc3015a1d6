#include "session.hpp"

#include <cmath>

namespace autodrone::server {
namespace {

const char* const kCommands = "pause, resume, step, speed, stop, add_obstacle, remove_obstacle";

}  // namespace

void Session::answer(const Request& r, const Key& key, bool accepted, const std::string& reason, const std::string& subject) {
  bridge_.reply(r, accepted, reason, subject);
  answered_[key] = {accepted, reason, subject};
  answered_order_.push_back(key);
  if (answered_order_.size() > 100000) {
    answered_.erase(answered_order_.front());
    answered_order_.pop_front();
  }
}

std::string Session::apply_command(Request& r, const Key& key) {
  // Orders and areas are checked by the world; the commands' own arguments here.
  if (r.client_id.empty()) return "client_id is empty";
  if (r.command == "pause") {
    run_.paused = true;
    step_budget_ = 0;
  } else if (r.command == "resume") {
    run_.paused = false;
    step_budget_ = 0;
    pace_.anchor(world_.time());
  } else if (r.command == "step") {
    if (r.steps < 1 || r.steps > 100000000) return "steps must be 1..100000000";
    if (!run_.paused) return "step needs a paused simulation (send pause first)";
    step_budget_ += r.steps;
  } else if (r.command == "speed") {
    if (!std::isfinite(r.value) || r.value < 0 || r.value > 1e6) return "speed must be a number in 0..1e6 (0 = as fast as possible)";
    run_.speed = pace_.speed = r.value;
    pace_.anchor(world_.time());
  } else if (r.command == "stop") {
    stop_requested_ = true;
    stop_key_ = key;
  } else if (r.command == "add_obstacle" || r.command == "remove_obstacle") {
    const bool add = r.command == "add_obstacle";
    const sim::SubmitResult res = world_.change_area(r.polygon, add, "by client " + r.client_id);
    if (!res.accepted) return res.reason;
    bridge_.publish_world_if_changed();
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
    if (auto seen = answered_.find(key); seen != answered_.end()) {
      bridge_.reply(r, seen->second.accepted, seen->second.reason, seen->second.subject);
      continue;
    }
    if (r.is_order) {
      const sim::SubmitResult res = r.client_id.empty() ? sim::SubmitResult{false, "client_id is empty"} : world_.submit(r.order);
      answer(r, key, res.accepted, res.reason, r.order.id);
      continue;
    }
    const bool was_stopping = stop_requested_;
    const std::string why = apply_command(r, key);
    answer(r, key, why.empty(), why, r.command);
    // A stop's reply written before the server matched the client's reply reader is lost.
    if (stop_requested_ && !was_stopping) stop_heard_ = bridge_.replies_reach_every_client();
  }
  return any;
}

bool Session::stepped() { return step_budget_ > 0 && --step_budget_ == 0; }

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
