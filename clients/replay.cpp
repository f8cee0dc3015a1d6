// autodrone-replay FILE: publishes a recording of autodrone-record (JSON
// lines or MCAP, told apart by the file's first bytes) with the topics,
// types, QoS and timing of the live server, so subscribers cannot tell the
// difference. Clients' requests in the recording are not replayed
// (they would reach a live server) unless --requests is given.
// Exit 0 when done, 1 on a DDS failure, 2 on a usage error or a bad file.
#include "autodrone/dds/secure_option.hpp"
#include "common.hpp"

#include "autodrone/mcap/mcap.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

namespace {

struct Entry {
  double t;
  const autodrone::dds::TopicInfo* topic;
  nlohmann::json sample;
};

// An MCAP recording's messages as entries: /map -> rt/map, /autodrone/x -> autodrone/x.
// JSON messages are checked as JSON lines are; CDR ones decoded by the topic's CDR reader.
// Returns an error text, or "" when every message was read.
std::string read_mcap(const std::string& file, bool requests, std::vector<Entry>& entries) {
  namespace dds = autodrone::dds;
  const autodrone::mcap::Reader bag(file);
  std::uint64_t first = 0;
  bool any = false;
  for (const autodrone::mcap::Message& m : bag.messages()) {
    const autodrone::mcap::Channel& ch = bag.channel(m.channel_id);
    const std::string name = ch.topic.rfind("/autodrone/", 0) == 0 ? ch.topic.substr(1) : "rt" + ch.topic;
    const dds::TopicInfo* t = dds::find_topic(name);
    if (!t) return "channel " + ch.topic + ": not an AutoDrone topic";
    if (t->from_clients && !requests) continue;
    if (!any) first = m.log_time, any = true;
    nlohmann::json sample;
    void* probe = dds_alloc(t->descriptor->m_size);
    try {
      if (ch.message_encoding == "json") {
        sample = nlohmann::json::parse(m.data);
        t->from_json(sample, probe);
      } else if (ch.message_encoding == "cdr" && t->from_cdr) {
        t->from_cdr(m.data, probe);
        sample = t->to_json(probe);
      } else {
        throw std::runtime_error("message encoding \"" + ch.message_encoding + "\" is not one this replayer reads");
      }
    } catch (const std::exception& e) {
      dds_sample_free(probe, t->descriptor, DDS_FREE_ALL);
      return "channel " + ch.topic + ", message " + std::to_string(m.sequence) + ": " + e.what();
    }
    dds_sample_free(probe, t->descriptor, DDS_FREE_ALL);
    entries.push_back({static_cast<double>(m.log_time - std::min(first, m.log_time)) / 1e9, t, std::move(sample)});
  }
  return "";
}
}  // namespace

int main(int argc, char** argv) {
  using namespace autodrone::clients;
  CLI::App app{"Replay a recording of autodrone-record"};
  std::string file;
  double speed = 1, wait = 2;
  int domain = 0;
  bool requests = false;
  app.add_option("file", file, "recording (JSON lines or MCAP)")->required();
  app.add_option("--speed", speed, "replay speed factor")->check(CLI::Range(1e-3, 1e6));
  app.add_option("--wait", wait, "seconds to wait for subscribers to match before publishing")->check(CLI::NonNegativeNumber);
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  autodrone::dds::add_secure_option(app);
  app.add_flag("--requests", requests, "also replay the clients' order and command requests");
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;

  std::ifstream in(file);
  if (!in) {
    std::fprintf(stderr, "autodrone-replay: %s: cannot read\n", file.c_str());
    return kUsage;
  }
  std::vector<Entry> entries;
  const bool is_mcap = autodrone::mcap::looks_like_mcap(file);
  if (is_mcap) {
    try {
      if (const std::string why = read_mcap(file, requests, entries); !why.empty()) {
        std::fprintf(stderr, "autodrone-replay: %s: %s\n", file.c_str(), why.c_str());
        return kUsage;
      }
    } catch (const autodrone::mcap::Error& e) {
      std::fprintf(stderr, "autodrone-replay: %s\n", e.what());
      return kUsage;
    }
  }
  std::string line;
  for (int n = 1; !is_mcap && std::getline(in, line); ++n) {
    auto bad = [&](const std::string& why) {
      std::fprintf(stderr, "autodrone-replay: %s:%d: %s\n", file.c_str(), n, why.c_str());
      return kUsage;
    };
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return bad("not a JSON object");
    if (n == 1) {
      if (!j.contains("autodrone_recording")) return bad("not an autodrone-record file (no header line)");
      continue;
    }
    if (!j.contains("t") || !j["t"].is_number() || !j.contains("topic") || !j["topic"].is_string() || !j.contains("sample"))
      return bad("expected {\"t\": s, \"topic\": name, \"sample\": {...}}");
    const dds::TopicInfo* t = dds::find_topic(j["topic"].get<std::string>());
    if (!t) return bad("unknown topic '" + j["topic"].get<std::string>() + "'");
    if (t->from_clients && !requests) continue;
    // Check the sample now, so that nothing half-replayed happens on a bad file.
    void* probe = dds_alloc(t->descriptor->m_size);
    try {
      t->from_json(j["sample"], probe);
    } catch (const std::exception& e) {
      dds_sample_free(probe, t->descriptor, DDS_FREE_ALL);
      return bad(std::string("sample.") + e.what());
    }
    dds_sample_free(probe, t->descriptor, DDS_FREE_ALL);
    entries.push_back({j["t"].get<double>(), t, std::move(j["sample"])});
  }
  install_stop_signals();
  try {
    dds::Participant p(static_cast<dds_domainid_t>(domain));
    std::map<const dds::TopicInfo*, std::unique_ptr<AnyTopic>> topics;
    std::map<const dds::TopicInfo*, std::unique_ptr<AnyWriter>> writers;
    for (const Entry& e : entries)
      if (!writers.count(e.topic)) {
        topics[e.topic] = std::make_unique<AnyTopic>(p, *e.topic);
        writers[e.topic] = std::make_unique<AnyWriter>(p, *topics[e.topic]);
      }
    const auto wait_until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
    bool all_matched = true;
    for (auto& [info, w] : writers) {
      bool matched = false;
      while (!(matched = dds::wait_for_matched_publication(w->get(), 1, 10ms)) && std::chrono::steady_clock::now() < wait_until) {
      }
      all_matched = all_matched && matched;
    }
    // Discovery is not symmetric: a writer that sees its reader can be seen
    // by it a little later, and a volatile reader misses what came before.
    // A quarter second more (at most --wait) lets the reader side catch up.
    if (all_matched && wait > 0) std::this_thread::sleep_for(std::min(250ms, std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::duration<double>(wait))));
    const auto t0 = std::chrono::steady_clock::now();
    const double first = entries.empty() ? 0 : entries.front().t;
    for (const Entry& e : entries) {
      if (stop_requested()) break;
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>((e.t - first) / speed)));
      writers[e.topic]->write(e.sample);
    }
    // Reliable samples still in flight reach their readers before we leave.
    for (auto& [info, w] : writers)
      if (info->profile != dds::Profile::sensor_data) (void)dds_wait_for_acks(w->get(), DDS_SECS(2));
    std::fprintf(stderr, "autodrone-replay: %zu samples\n", entries.size());
    return kOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-replay: %s\n", e.what());
    return kFailed;
  }
}
