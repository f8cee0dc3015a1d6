#pragma once
// What the AutoDrone clients share beyond idl's RAII wrapper: untyped readers
// and writers for any topic of the table (echo, record, replay), and the
// request/reply exchange (order, ctl). Header-only; each client stays short.

#include "autodrone/dds/dds.hpp"
#include "autodrone/dds/topics.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <thread>

// Set by SIGINT and SIGTERM once install_stop_signals() ran.
inline volatile std::sig_atomic_t autodrone_clients_stop = 0;
extern "C" inline void autodrone_clients_on_stop_signal(int) { autodrone_clients_stop = 1; }

namespace autodrone::clients {

/// Makes Ctrl-C and SIGTERM end the client's loop (see stop_requested) instead of killing it.
inline void install_stop_signals() {
  std::signal(SIGINT, autodrone_clients_on_stop_signal);
  std::signal(SIGTERM, autodrone_clients_on_stop_signal);
}
/// True once SIGINT or SIGTERM arrived.
inline bool stop_requested() { return autodrone_clients_stop != 0; }

namespace dds = autodrone::dds;
using namespace std::chrono_literals;

/// Exit codes shared by every client.
enum Exit { kOk = 0, kFailed = 1, kUsage = 2 };

/// Parses the command line: returns -1 to go on, else the exit code (0 after
/// --help, kUsage on a usage error, with CLI11's message).
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }
}

/// A client id unique on this machine: program, host, pid and a random tag.
inline std::string make_client_id(const char* program) {
  char host[64] = "host";
  (void)gethostname(host, sizeof host - 1);
  std::random_device rd;
  return std::string(program) + "@" + host + ":" + std::to_string(getpid()) + ":" + std::to_string(rd() % 100000);
}

/// A topic of the table with a reader or a writer, samples as untyped pointers.
class AnyTopic {
 public:
  AnyTopic(const dds::Participant& p, const dds::TopicInfo& info)
      : info_(info),
        topic_(dds::check(dds_create_topic(p.get(), info.descriptor, std::string(info.name).c_str(), nullptr, nullptr),
                          "dds_create_topic " + std::string(info.name))) {}
  const dds::TopicInfo& info() const { return info_; }
  dds_entity_t get() const { return topic_.get(); }

 private:
  const dds::TopicInfo& info_;
  dds::Entity topic_;
};

class AnyReader {
 public:
  AnyReader(const dds::Participant& p, const AnyTopic& t)
      : topic_(t), reader_(dds::check(dds_create_reader(p.get(), t.get(), dds::qos_for(t.info()).get(), nullptr), "dds_create_reader")) {}
  /// Calls f(json sample, info) for each valid sample taken; returns the count.
  int take(const std::function<void(const nlohmann::json&, const dds_sample_info_t&)>& f) {
    int valid = 0;
    for (;;) {
      void* samples[32] = {};
      dds_sample_info_t infos[32];
      const dds_return_t n = dds::check(dds_take(reader_.get(), samples, infos, 32, 32), "dds_take");
      for (dds_return_t i = 0; i < n; ++i)
        if (infos[i].valid_data) { ++valid; f(topic_.info().to_json(samples[i]), infos[i]); }
      if (n > 0) dds::check(dds_return_loan(reader_.get(), samples, n), "dds_return_loan");
      if (n < 32) return valid;
    }
  }
  /// Calls f(serialized bytes, info) for each valid sample taken, as DDS
  /// carries it (the 4-byte CDR header first); returns the count.
  int take_serialized(const std::function<void(const std::string&, const dds_sample_info_t&)>& f) {
    int valid = 0;
    for (;;) {
      struct ddsi_serdata* samples[32] = {};
      dds_sample_info_t infos[32];
      const dds_return_t n = dds::check(dds_takecdr(reader_.get(), samples, 32, infos, 0), "dds_takecdr");
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          std::string bytes(ddsi_serdata_size(samples[i]), '\0');
          ddsi_serdata_to_ser(samples[i], 0, bytes.size(), bytes.data());
          ++valid;
          f(bytes, infos[i]);
        }
        ddsi_serdata_unref(samples[i]);
      }
      if (n < 32) return valid;
    }
  }
  dds_entity_t get() const { return reader_.get(); }
  const dds::TopicInfo& info() const { return topic_.info(); }

 private:
  const AnyTopic& topic_;
  dds::Entity reader_;
};

class AnyWriter {
 public:
  AnyWriter(const dds::Participant& p, const AnyTopic& t)
      : topic_(t), writer_(dds::check(dds_create_writer(p.get(), t.get(), dds::qos_for(t.info()).get(), nullptr), "dds_create_writer")) {}
  /// Builds the sample from JSON (std::runtime_error naming the field) and writes it.
  void write(const nlohmann::json& j) {
    const dds_topic_descriptor_t* desc = topic_.info().descriptor;
    void* sample = dds_alloc(desc->m_size);
    try {
      topic_.info().from_json(j, sample);
      dds_return_t rc;
      // A full keep-all history: wait for readers to catch up rather than drop.
      while ((rc = dds_write(writer_.get(), sample)) == DDS_RETCODE_TIMEOUT) std::this_thread::sleep_for(1ms);
      dds::check(rc, "dds_write " + std::string(topic_.info().name));
    } catch (...) {
      dds_sample_free(sample, desc, DDS_FREE_ALL);
      throw;
    }
    dds_sample_free(sample, desc, DDS_FREE_ALL);
  }
  dds_entity_t get() const { return writer_.get(); }

 private:
  const AnyTopic& topic_;
  dds::Entity writer_;
};

/// Waits until `reader` matches at least n writers; false on timeout.
inline bool wait_subscription_matched(dds_entity_t reader, uint32_t n, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    dds_subscription_matched_status_t st{};
    dds::check(dds_get_subscription_matched_status(reader, &st), "dds_get_subscription_matched_status");
    if (st.current_count >= n) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(10ms);
  }
}

/// Sends one request (fill sets every field but client_id and request_id) and
/// waits for its reply. Prints the reply as JSON on stdout. Returns kOk if
/// accepted, kFailed if rejected or no server answered within `timeout`.
template <class T>
int request(dds_domainid_t domain, const dds_topic_descriptor_t& desc, const char* topic, const char* program,
            const std::function<void(T&)>& fill, std::chrono::milliseconds timeout) {
  dds::Participant p(domain);
  dds::Topic<T> req_topic(p, desc, topic);
  dds::Topic<autodrone_msg_Reply> reply_topic(p, autodrone_msg_Reply_desc, dds::kReplyTopic);
  dds::Writer<T> writer(p, req_topic, dds::qos_for(*dds::find_topic(topic)));
  dds::Reader<autodrone_msg_Reply> replies(p, reply_topic, dds::qos_for(*dds::find_topic(dds::kReplyTopic)));
  const auto until = std::chrono::steady_clock::now() + timeout;
  auto left = [&] { return std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()); };
  // Both directions must be matched, or the request or its reply could be lost.
  if (!writer.wait_matched(1, left()) || !wait_subscription_matched(replies.get(), 1, std::max(left(), 0ms))) {
    std::fprintf(stderr, "%s: no AutoDrone server on domain %u answered within %.1f s\n", program, domain, static_cast<double>(timeout.count()) / 1000.0);
    return kFailed;
  }
  const std::string client_id = make_client_id(program);
  T sample{};
  fill(sample);
  sample.client_id = const_cast<char*>(client_id.c_str());
  sample.request_id = 1;
  writer.write(sample);
  // Discovery is not symmetric: the server may not know our reply reader yet
  // when it answers. Re-send the same request now and then; the server answers
  // a repeated (client_id, request_id) with its first reply, applying it once.
  auto resend = std::chrono::steady_clock::now() + 1s;
  while (left() > 0ms) {
    replies.wait(std::clamp(left(), 1ms, 200ms));
    if (std::chrono::steady_clock::now() >= resend) {
      writer.write(sample);
      resend = std::chrono::steady_clock::now() + 2s;
    }
    int verdict = -1;
    replies.take([&](const autodrone_msg_Reply& r, const dds_sample_info_t&) {
      if (client_id != r.client_id || r.request_id != 1) return;
      std::printf("%s\n", dds::to_json(r).dump().c_str());
      verdict = r.accepted ? kOk : kFailed;
    });
    if (verdict >= 0) return verdict;
  }
  std::fprintf(stderr, "%s: the server sent no reply within %.1f s\n", program, static_cast<double>(timeout.count()) / 1000.0);
  return kFailed;
}

/// "X,Y" -> two doubles (nan and inf are accepted: the server judges them).
inline bool parse_point(const std::string& s, double& x, double& y) {
  const auto comma = s.find(',');
  if (comma == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    x = std::stod(s.substr(0, comma), &a);
    y = std::stod(s.substr(comma + 1), &b);
    return a == comma && b == s.size() - comma - 1;
  } catch (const std::exception&) {
    return false;
  }
}

/// "X,Y" or "X,Y,Z" (z = 0 when left out).
inline bool parse_point_at_altitude(const std::string& s, double& x, double& y, double& z) {
  z = 0;
  const auto last = s.rfind(',');
  if (last != std::string::npos && s.find(',') != last) {
    try {
      std::size_t c = 0;
      z = std::stod(s.substr(last + 1), &c);
      if (c != s.size() - last - 1) return false;
    } catch (const std::exception&) {
      return false;
    }
    return parse_point(s.substr(0, last), x, y);
  }
  return parse_point(s, x, y);
}

}  // namespace autodrone::clients
