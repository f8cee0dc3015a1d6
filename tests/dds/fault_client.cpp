// Fault injection against a running server, for tests/dds/faults_test.sh:
//   fault_client churn N    N times: a participant joins, reads a Status, leaves
//   fault_client flood N    N malformed requests of every kind, then checks each was answered
//   fault_client stall S    a reliable keep-all reader of DroneState and Event that never reads, for S seconds
// Every DDS call is checked (the wrapper throws); exit 0 when the server
// behaved, 1 with the reason when it did not.
#include "autodrone/dds/dds.hpp"
#include "autodrone/dds/topics.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace dds = autodrone::dds;
using namespace std::chrono_literals;

namespace {

int churn(dds_domainid_t domain, int n) {
  int got = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    dds::Participant p(domain);
    dds::Topic<autodrone_msg_Status> t(p, autodrone_msg_Status_desc, dds::kStatusTopic);
    dds::Reader<autodrone_msg_Status> r(p, t, dds::qos_for(*dds::find_topic(dds::kStatusTopic)));
    // Every tenth one stays until the server's latest Status arrives (transient-local): the join worked.
    if (i % 10 == 0) {
      bool seen = false;
      for (int k = 0; k < 100 && !seen; ++k) r.wait(50ms), seen = r.take([](const autodrone_msg_Status&, const dds_sample_info_t&) {}) > 0;
      if (!seen) { std::fprintf(stderr, "churn %d: no Status within 5 s\n", i); return 1; }
      ++got;
    }
  }
  std::printf("churn: %d participants joined and left in %.1f s, %d read a Status\n", n,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), got);
  return 0;
}

int flood(dds_domainid_t domain, int n) {
  dds::Participant p(domain);
  dds::Topic<autodrone_msg_OrderRequest> ot(p, autodrone_msg_OrderRequest_desc, dds::kOrderRequestTopic);
  dds::Topic<autodrone_msg_CommandRequest> ct(p, autodrone_msg_CommandRequest_desc, dds::kCommandRequestTopic);
  dds::Topic<autodrone_msg_Reply> rt(p, autodrone_msg_Reply_desc, dds::kReplyTopic);
  dds::Writer<autodrone_msg_OrderRequest> orders(p, ot, dds::qos_for(*dds::find_topic(dds::kOrderRequestTopic)));
  dds::Writer<autodrone_msg_CommandRequest> commands(p, ct, dds::qos_for(*dds::find_topic(dds::kCommandRequestTopic)));
  dds::Reader<autodrone_msg_Reply> replies(p, rt, dds::qos_for(*dds::find_topic(dds::kReplyTopic)));
  if (!orders.wait_matched(1, 10s) || !commands.wait_matched(1, 10s)) { std::fprintf(stderr, "flood: no server\n"); return 1; }
  std::this_thread::sleep_for(500ms);  // the server's reply writer finds our reader
  const std::string client = "flood-" + std::to_string(std::rand());
  const std::string huge(1 << 20, 'x');  // a 1 MB string
  std::vector<autodrone_msg_Point2> many(100000);
  for (std::size_t i = 0; i < many.size(); ++i) {
    const double a = 6.283185307 * static_cast<double>(i) / static_cast<double>(many.size());
    many[i] = {std::cos(a) * 40 + 50, std::sin(a) * 40 + 50};
  }
  const double bad[] = {NAN, INFINITY, -INFINITY, -1e308, 1e308, -5, 1e9};
  const char* const unknown[] = {"explode", "", "PAUSE", "step\n", "speed; rm -rf /", "\xff\xfe"};
  many.back() = {NAN, NAN};  // one bad point among 100 000
  // Sent in batches of 50, each re-sent until answered: every request gets its reply.
  std::map<std::uint64_t, int> answer;  // -1 none yet, 0 refused, 1 accepted
  auto send = [&](int i) {
    const std::uint64_t id = static_cast<std::uint64_t>(i);
    if (i % 2) {
      autodrone_msg_OrderRequest o{};
      o.client_id = const_cast<char*>(client.c_str());
      o.request_id = id;
      std::string oid = i % 5 == 1 ? huge : "flood-" + std::to_string(i);
      o.order_id = const_cast<char*>(oid.c_str());
      o.x = bad[i % 7], o.y = bad[(i / 7) % 7], o.z = bad[(i / 3) % 7];
      o.payload_kg = bad[(i / 11) % 7];
      o.deadline_s = bad[(i / 13) % 7];
      o.priority = i % 3 ? 2147483647 : -2147483647 - 1;
      orders.write(o);
      return;
    }
    autodrone_msg_CommandRequest c{};
    c.client_id = const_cast<char*>(client.c_str());
    c.request_id = id;
    std::string cmd = (i / 2) % 3 == 0 ? std::string(i % 4 ? "add_obstacle" : "remove_obstacle") : unknown[i % 6];
    if (i % 7 == 0) cmd = "step";
    c.command = const_cast<char*>(cmd.c_str());
    c.steps = i % 7 == 0 ? -1 : 0;
    c.value = bad[i % 7];
    // Polygons of 100 000 points (one of them NaN), with a NaN and an infinity, of 2 points, and of none.
    std::vector<autodrone_msg_Point2> pts;
    if (i % 8 == 2) pts = many;
    else if (i % 8 == 4) pts = {{NAN, 1}, {2, INFINITY}, {3, 3}};
    else if (i % 8 == 6) pts = {{1, 1}, {2, 2}};
    c.polygon._buffer = pts.data();
    c.polygon._length = c.polygon._maximum = static_cast<uint32_t>(pts.size());
    c.polygon._release = false;
    c.height_m = bad[(i / 5) % 7];
    commands.write(c);
  };
  const auto t0 = std::chrono::steady_clock::now();
  for (int first = 1; first <= n; first += 50) {
    const int last = std::min(n, first + 49);
    for (int i = first; i <= last; ++i) answer[static_cast<std::uint64_t>(i)] = -1, send(i);
    const auto until = std::chrono::steady_clock::now() + 30s;
    auto resend = std::chrono::steady_clock::now() + 1s;
    for (;;) {
      replies.wait(50ms);
      replies.take([&](const autodrone_msg_Reply& r, const dds_sample_info_t&) {
        if (client == r.client_id && answer.count(r.request_id)) answer[r.request_id] = r.accepted ? 1 : 0;
      });
      int missing = 0;
      for (int i = first; i <= last; ++i) missing += answer[static_cast<std::uint64_t>(i)] < 0;
      if (missing == 0) break;
      if (std::chrono::steady_clock::now() > until) { std::fprintf(stderr, "flood: %d requests of %d..%d never answered\n", missing, first, last); return 1; }
      if (std::chrono::steady_clock::now() > resend) {
        for (int i = first; i <= last; ++i)
          if (answer[static_cast<std::uint64_t>(i)] < 0) send(i);
        resend = std::chrono::steady_clock::now() + 1s;
      }
    }
  }
  int accepted = 0;
  for (const auto& [id, a] : answer) accepted += a == 1;
  std::printf("flood: %d malformed requests sent and answered in %.1f s, %d accepted\n", n,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), accepted);
  if (accepted) { std::fprintf(stderr, "flood: %d malformed requests were accepted\n", accepted); return 1; }
  return 0;
}

int stall(dds_domainid_t domain, double seconds) {
  dds::Participant p(domain);
  dds::Topic<autodrone_msg_DroneState> st(p, autodrone_msg_DroneState_desc, dds::kDroneStateTopic);
  dds::Topic<autodrone_msg_Event> et(p, autodrone_msg_Event_desc, dds::kEventTopic);
  dds::Reader<autodrone_msg_DroneState> states(p, st, dds::Qos::reliable_keep_all(1 << 20));
  dds::Reader<autodrone_msg_Event> events(p, et, dds::Qos::reliable_keep_all(1 << 20));
  std::printf("stall: reading nothing for %.0f s\n", seconds);
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) { std::fprintf(stderr, "usage: fault_client DOMAIN churn N | flood N | stall SECONDS\n"); return 2; }
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  const std::string mode = argv[2];
  try {
    if (mode == "churn") return churn(domain, std::atoi(argv[3]));
    if (mode == "flood") return flood(domain, std::atoi(argv[3]));
    if (mode == "stall") return stall(domain, std::atof(argv[3]));
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "fault_client: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "fault_client: unknown mode %s\n", mode.c_str());
  return 2;
}
