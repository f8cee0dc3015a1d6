// autodrone-view [--port 8080] [--domain N]: the live view in a browser.
// Reads the AutoDrone topics like the other clients, serves the page and a
// WebSocket on 127.0.0.1 only, streams compact binary frames (frame.hpp) at
// --fps, and turns the page's clicks into orders and commands, as
// autodrone-order and autodrone-ctl send them. Exit 0 on Ctrl-C or SIGTERM,
// 1 if DDS fails, 2 on a usage error or a port it cannot listen on.
#include "autodrone/dds/secure_option.hpp"
#include "../common.hpp"
#include "frame.hpp"
#include "web_server.hpp"

#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <set>

namespace autodrone::view {
// The page's files, embedded at build time (clients/view/embed.cmake).
Assets page_assets();
}  // namespace autodrone::view

namespace {

using namespace autodrone::clients;
namespace av = autodrone::view;
using json = nlohmann::json;

// What the page asked for, handed from the web thread to the DDS loop.
struct Inbox {
  std::mutex mutex;
  std::deque<std::pair<std::uint64_t, std::string>> messages;
  std::deque<std::pair<std::uint64_t, bool>> sessions;
};

// A request waiting for its reply: re-sent until answered (the server answers a
// repeat with its first reply), given up after 10 s.
struct Pending {
  std::uint64_t session = 0;
  bool order = false;
  json sample;
  std::chrono::steady_clock::time_point first, last;
};

json world_message(const json& world) {
  json m = world;
  m["op"] = "world";
  return m;
}

// The page's request as a DDS sample, or the reason it is refused.
std::string to_request(const json& in, const std::string& client_id, std::uint64_t request_id, json& sample, bool& is_order) {
  const std::string op = in.value("op", "");
  auto number = [&](const char* k, double fallback) -> double {
    if (!in.contains(k)) return fallback;
    if (!in[k].is_number()) throw std::invalid_argument(std::string(k) + " must be a number");
    return in[k].get<double>();
  };
  if (op == "order") {
    is_order = true;
    sample = {{"client_id", client_id}, {"request_id", request_id}, {"order_id", ""},       {"x", number("x", NAN)},
              {"y", number("y", NAN)},  {"payload_kg", number("payload_kg", 0.5)},          {"deadline_s", number("deadline_s", -1)},
              {"priority", 0},          {"z", number("z", 0)}};
    return "";
  }
  if (op == "command") {
    is_order = false;
    const std::string command = in.value("command", "");
    if (command != "pause" && command != "resume" && command != "step" && command != "speed")
      return "the view sends pause, resume, step or speed, not \"" + command + "\"";
    const double steps = number("steps", 1), value = number("value", 0);
    if (command == "step" && (!(steps >= 1) || steps > 1e9 || std::floor(steps) != steps)) return "step needs a whole number of steps, 1 or more";
    sample = {{"client_id", client_id}, {"request_id", request_id}, {"command", command}, {"steps", static_cast<long long>(steps)},
              {"value", value},         {"polygon", json::array()}, {"height_m", 0.0}};
    return "";
  }
  return op.empty() ? "a message needs \"op\"" : "unknown op \"" + op + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The live view of an AutoDrone server, in a browser"};
  int domain = 0, port = 8080;
  double fps = 20;
  app.add_option("--port", port, "HTTP port on 127.0.0.1 (0: any free port)")->check(CLI::Range(0, 65535));
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  autodrone::dds::add_secure_option(app);
  app.add_option("--fps", fps, "frames a second sent to each browser (at most)")->check(CLI::Range(1.0, 120.0));
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  install_stop_signals();

  Inbox inbox;
  std::optional<av::WebServer> web;
  try {
    av::WebServerDef def;
    def.port = static_cast<std::uint16_t>(port);
    def.assets = av::page_assets();
    def.on_message = [&](std::uint64_t s, std::string m) {
      std::lock_guard lock(inbox.mutex);
      inbox.messages.emplace_back(s, std::move(m));
    };
    def.on_session = [&](std::uint64_t s, bool open) {
      std::lock_guard lock(inbox.mutex);
      inbox.sessions.emplace_back(s, open);
    };
    web.emplace(std::move(def));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-view: %s\n", e.what());
    return kUsage;
  }
  std::printf("autodrone-view: http://127.0.0.1:%u/ (DDS domain %d)\n", web->port(), domain);
  std::fflush(stdout);

  try {
    dds::Participant p(static_cast<dds_domainid_t>(domain));
    std::map<std::string, std::unique_ptr<AnyTopic>> topics;
    std::map<std::string, std::unique_ptr<AnyReader>> readers;
    dds::WaitSet ws(p);
    for (const char* name : {dds::kWorldTopic, dds::kObstacleStateTopic, dds::kPlanTopic, dds::kEventTopic, dds::kStatusTopic, dds::kReplyTopic})
      topics[name] = std::make_unique<AnyTopic>(p, *dds::find_topic(name));
    // DroneState is the bulk of the traffic (every drone at --rate): read it
    // typed, straight into the frame, and as JSON only for the drones followed.
    dds::Topic<autodrone_msg_DroneState> state_topic(p, autodrone_msg_DroneState_desc, dds::kDroneStateTopic);
    dds::Reader<autodrone_msg_DroneState> states(p, state_topic, dds::qos_for(*dds::find_topic(dds::kDroneStateTopic)));
    ws.add(states.get());
    for (const char* name : {dds::kWorldTopic, dds::kObstacleStateTopic, dds::kPlanTopic, dds::kEventTopic, dds::kStatusTopic, dds::kReplyTopic}) {
      readers[name] = std::make_unique<AnyReader>(p, *topics[name]);
      ws.add(readers[name]->get());
    }
    // A view whose --secure identity may not order or command (a viewer's)
    // still shows everything; its page's requests are refused with the reason.
    std::unique_ptr<AnyWriter> orders_out, commands_out;
    std::string read_only;
    try {
      for (const char* name : {dds::kOrderRequestTopic, dds::kCommandRequestTopic}) topics[name] = std::make_unique<AnyTopic>(p, *dds::find_topic(name));
      orders_out = std::make_unique<AnyWriter>(p, *topics[dds::kOrderRequestTopic]);
      commands_out = std::make_unique<AnyWriter>(p, *topics[dds::kCommandRequestTopic]);
    } catch (const dds::Error& e) {
      if (e.code() != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) throw;
      read_only = std::string("this view may not order or command: ") + e.what();
      std::fprintf(stderr, "autodrone-view: %s\n", read_only.c_str());
    }
    const std::string client_id = make_client_id("autodrone-view");
    std::uint64_t next_request = 1;
    std::map<std::uint64_t, Pending> pending;

    json world;  // the latest World sample, as the page gets it
    std::map<int, av::FrameDrone> drones;
    std::set<int> followed_now;  // drones some page follows: their samples are kept as JSON too
    std::map<int, json> followed_state, obstacles, plans;
    std::set<int> plans_changed;
    std::map<std::string, json> orders;  // id -> {x, y, state}
    std::deque<json> recent_events;      // for pages that open later
    json events_batch = json::array();
    json status;
    std::set<std::uint64_t> sessions;
    std::map<std::uint64_t, int> following;  // session -> drone
    std::uint32_t sequence = 0;
    const auto frame_period = std::chrono::duration<double>(1.0 / fps);
    auto next_frame = std::chrono::steady_clock::now();

    // kind: "order" or "command", what the page asked for.
    auto send_reply = [&](std::uint64_t session, const std::string& kind, bool accepted, const std::string& reason, const std::string& subject) {
      web->send(session, json{{"op", "reply"}, {"kind", kind}, {"accepted", accepted}, {"reason", reason}, {"subject", subject}}.dump());
    };

    while (!stop_requested()) {
      ws.wait(std::chrono::milliseconds(5));
      readers[dds::kWorldTopic]->take([&](const json& j, const dds_sample_info_t&) {
        world = j;
        web->broadcast(world_message(world).dump());
      });
      states.take([&](const autodrone_msg_DroneState& d, const dds_sample_info_t&) {
        av::FrameDrone& f = drones[d.id];
        f.id = d.id;
        f.x = static_cast<float>(d.x), f.y = static_cast<float>(d.y), f.z = static_cast<float>(d.z);
        f.heading_deg = static_cast<float>(d.heading_deg);
        f.speed = static_cast<float>(std::hypot(d.vx, d.vy));
        f.phase = static_cast<std::uint8_t>(d.phase);
        f.battery = static_cast<std::uint8_t>(std::lround(std::clamp(d.battery_fraction, 0.0, 1.0) * 255));
        f.flags = static_cast<std::uint8_t>((d.returning ? 1 : 0) | (d.order && d.order[0] ? 2 : 0));
        f.base = static_cast<std::uint8_t>(std::clamp(d.base, 0, 255));
        if (followed_now.count(d.id)) followed_state[d.id] = dds::to_json(d);
      });
      readers[dds::kObstacleStateTopic]->take([&](const json& j, const dds_sample_info_t&) { obstacles[j["id"].get<int>()] = j; });
      readers[dds::kPlanTopic]->take([&](const json& j, const dds_sample_info_t&) {
        const int d = j["drone"].get<int>();
        plans[d] = j;
        plans_changed.insert(d);
      });
      readers[dds::kEventTopic]->take([&](const json& e, const dds_sample_info_t&) {
        const std::string type = e["type"].get<std::string>(), order = e["order"].get<std::string>();
        if (type == "order_released") orders[order] = {{"id", order}, {"x", e["where"]["x"]}, {"y", e["where"]["y"]}, {"state", "pending"}};
        else if (type == "delivered" && orders.count(order)) orders[order]["state"] = "delivered";
        else if (type == "order_rejected") orders[order] = {{"id", order}, {"x", e["where"]["x"]}, {"y", e["where"]["y"]}, {"state", "rejected"}};
        if (type == "phase_changed" || type == "replanned") return;  // too many to be news; the frames show them
        events_batch.push_back(e);
        recent_events.push_back(e);
        while (recent_events.size() > 50) recent_events.pop_front();
      });
      readers[dds::kStatusTopic]->take([&](const json& j, const dds_sample_info_t&) { status = j; });
      readers[dds::kReplyTopic]->take([&](const json& r, const dds_sample_info_t&) {
        if (r["client_id"].get<std::string>() != client_id) return;
        const auto it = pending.find(r["request_id"].get<std::uint64_t>());
        if (it == pending.end()) return;
        send_reply(it->second.session, it->second.order ? "order" : "command", r["accepted"].get<bool>(), r["reason"].get<std::string>(),
                   r["subject"].get<std::string>());
        pending.erase(it);
      });

      // The pages: new ones get the whole picture; requests become DDS samples.
      std::deque<std::pair<std::uint64_t, std::string>> messages;
      std::deque<std::pair<std::uint64_t, bool>> session_changes;
      {
        std::lock_guard lock(inbox.mutex);
        messages.swap(inbox.messages);
        session_changes.swap(inbox.sessions);
      }
      for (const auto& [s, open] : session_changes) {
        if (!open) {
          sessions.erase(s), following.erase(s);
          followed_now.clear();
          for (const auto& [session, d] : following) followed_now.insert(d);
          continue;
        }
        sessions.insert(s);
        if (!world.is_null()) web->send(s, world_message(world).dump());
        json all = json::array();
        for (const auto& [d, plan] : plans) all.push_back(plan);
        web->send(s, json{{"op", "plans"}, {"plans", all}}.dump());
        json os = json::array();
        for (const auto& [id, o] : orders) os.push_back(o);
        web->send(s, json{{"op", "orders"}, {"orders", os}}.dump());
        web->send(s, json{{"op", "events"}, {"events", recent_events}}.dump());
      }
      for (auto& [s, text] : messages) {
        json in;
        try {
          in = json::parse(text);
        } catch (const json::parse_error&) {
          send_reply(s, "", false, "not JSON", "");
          continue;
        }
        if (!in.is_object()) {
          send_reply(s, "", false, "a message is a JSON object", "");
          continue;
        }
        if (in.value("op", "") == "follow") {
          if (in.contains("drone") && in["drone"].is_number_integer()) following[s] = in["drone"].get<int>();
          else following.erase(s);
          followed_now.clear();
          for (const auto& [session, d] : following) followed_now.insert(d);
          continue;
        }
        Pending req;
        std::string why;
        try {
          why = to_request(in, client_id, next_request, req.sample, req.order);
        } catch (const std::invalid_argument& e) {
          why = e.what();
        }
        if (why.empty() && !read_only.empty()) why = read_only;
        if (!why.empty()) {
          send_reply(s, in.value("op", ""), false, why, in.value("op", ""));
          continue;
        }
        req.session = s;
        req.first = req.last = std::chrono::steady_clock::now();
        (req.order ? *orders_out : *commands_out).write(req.sample);
        pending[next_request++] = std::move(req);
      }
      const auto now = std::chrono::steady_clock::now();
      for (auto it = pending.begin(); it != pending.end();) {
        if (now - it->second.first > 10s) {
          send_reply(it->second.session, it->second.order ? "order" : "command", false, "no AutoDrone server answered within 10 s", "");
          it = pending.erase(it);
          continue;
        }
        if (now - it->second.last > 1s) {
          (it->second.order ? *orders_out : *commands_out).write(it->second.sample);
          it->second.last = now;
        }
        ++it;
      }

      if (now < next_frame) continue;
      next_frame = std::max(next_frame + std::chrono::duration_cast<std::chrono::steady_clock::duration>(frame_period), now);
      if (sessions.empty()) {
        events_batch = json::array(), plans_changed.clear();
        continue;
      }
      av::FrameStatus st;
      if (!status.is_null()) {
        st.sim_time = status["sim_time"].get<double>();
        st.real_time_factor = status["real_time_factor"].get<float>();
        st.speed = status["speed"].get<float>();
        st.paused = status["paused"].get<bool>();
        st.finished = status["finished"].get<bool>();
        st.orders = status["orders"].get<std::uint32_t>(), st.pending = status["pending"].get<std::uint32_t>();
        st.delivered = status["delivered"].get<std::uint32_t>(), st.rejected = status["rejected"].get<std::uint32_t>();
        st.collisions = status["collisions"].get<std::uint32_t>(), st.separation_losses = status["separation_losses"].get<std::uint32_t>();
      }
      std::vector<av::FrameDrone> fd;
      fd.reserve(drones.size());
      for (const auto& [id, f] : drones) fd.push_back(f);
      std::vector<av::FrameObstacle> fo;
      for (const auto& [id, o] : obstacles)
        fo.push_back({o["position"]["x"].get<float>(), o["position"]["y"].get<float>(), o["width_m"].get<float>(), o["depth_m"].get<float>(),
                      o["height_m"].get<float>()});
      web->publish_frame(av::encode_frame(sequence++, st, fd, fo));
      if (!events_batch.empty()) web->broadcast(json{{"op", "events"}, {"events", events_batch}}.dump()), events_batch = json::array();
      if (!plans_changed.empty()) {
        json changed = json::array();
        for (int d : plans_changed) changed.push_back(plans[d]);
        web->broadcast(json{{"op", "plans"}, {"plans", changed}}.dump());
        plans_changed.clear();
      }
      for (const auto& [s, d] : following)
        if (const auto it = followed_state.find(d); it != followed_state.end()) web->send(s, json{{"op", "drone"}, {"state", it->second}}.dump());
    }
    const av::WebStats w = web->stats();
    std::fprintf(stderr, "autodrone-view: %llu sessions, %llu frames sent (%llu dropped for slow pages), %.0f bytes a frame\n",
                 static_cast<unsigned long long>(w.sessions_opened), static_cast<unsigned long long>(w.frames_sent),
                 static_cast<unsigned long long>(w.frames_dropped), w.frames_sent ? static_cast<double>(w.frame_bytes_sent) / static_cast<double>(w.frames_sent) : 0.0);
    return kOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-view: %s\n", e.what());
    return kFailed;
  }
}
