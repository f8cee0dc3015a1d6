// autodrone-record FILE: records every AutoDrone topic as JSON lines
// {"t": receive time in s since the start, "topic": DDS name, "sample": {...}},
// after a header line. Stops after --duration s or on Ctrl-C.
// Exit 0 if anything was recorded, 1 if nothing arrived, 2 on a usage error.
#include "common.hpp"

#include <fstream>
#include <memory>
#include <vector>

int main(int argc, char** argv) {
  using namespace autodrone::clients;
  CLI::App app{"Record every AutoDrone topic"};
  std::string file;
  double duration = 0;
  int domain = 0;
  app.add_option("file", file, "output file (JSON lines)")->required();
  app.add_option("--duration", duration, "seconds to record (default: until Ctrl-C)")->check(CLI::PositiveNumber);
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  std::ofstream out(file);
  if (!out) {
    std::fprintf(stderr, "autodrone-record: %s: cannot write\n", file.c_str());
    return kUsage;
  }
  install_stop_signals();
  try {
    dds::Participant p(static_cast<dds_domainid_t>(domain));
    std::vector<std::unique_ptr<AnyTopic>> topics;
    std::vector<std::unique_ptr<AnyReader>> readers;
    dds::WaitSet ws(p);
    for (const dds::TopicInfo& info : dds::topics()) {
      topics.push_back(std::make_unique<AnyTopic>(p, info));
      readers.push_back(std::make_unique<AnyReader>(p, *topics.back()));
      ws.add(readers.back()->get());
    }
    out << nlohmann::json{{"autodrone_recording", 1}, {"domain", domain}}.dump() << "\n";
    const auto t0 = std::chrono::steady_clock::now();
    long recorded = 0;
    for (;;) {
      const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (stop_requested() || (duration > 0 && now >= duration)) break;
      ws.wait(50ms);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (auto& r : readers)
        recorded += r->take([&](const nlohmann::json& j, const dds_sample_info_t&) {
          out << nlohmann::json{{"t", t}, {"topic", r->info().name}, {"sample", j}}.dump() << "\n";
        });
    }
    out.flush();
    if (!out) {
      std::fprintf(stderr, "autodrone-record: %s: write failed\n", file.c_str());
      return kFailed;
    }
    std::fprintf(stderr, "autodrone-record: %ld samples in %s\n", recorded, file.c_str());
    return recorded > 0 ? kOk : kFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-record: %s\n", e.what());
    return kFailed;
  }
}
