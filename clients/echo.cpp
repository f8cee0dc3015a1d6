// autodrone-echo TOPIC: prints samples as JSON lines, like `ros2 topic echo`.
// Exit 0 once --count samples arrived (or at --timeout / Ctrl-C if any did),
// 1 if none arrived, 2 on a usage error.
#include "autodrone/dds/secure_option.hpp"
#include "common.hpp"


int main(int argc, char** argv) {
  using namespace autodrone::clients;
  CLI::App app{"Print the samples of an AutoDrone topic as JSON lines"};
  std::string topic;
  int domain = 0, count = 0;
  double timeout = 0;
  app.add_option("topic", topic, "topic: world, drone_state, obstacle_state, plan, event, status, reply, map, drones/poses, clock, order_request, command_request (or its DDS name)")->required();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  autodrone::dds::add_secure_option(app);
  app.add_option("--count", count, "exit after this many samples")->check(CLI::PositiveNumber);
  app.add_option("--timeout", timeout, "give up after this many seconds")->check(CLI::PositiveNumber);
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  const dds::TopicInfo* info = dds::find_topic(topic);
  if (!info) {
    std::fprintf(stderr, "autodrone-echo: unknown topic '%s'\n", topic.c_str());
    return kUsage;
  }
  install_stop_signals();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  try {
    dds::Participant p(static_cast<dds_domainid_t>(domain));
    AnyTopic t(p, *info);
    AnyReader reader(p, t);
    dds::WaitSet ws(p);
    ws.add(reader.get());
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    int seen = 0;
    while (!stop_requested() && (count == 0 || seen < count)) {
      if (timeout > 0 && std::chrono::steady_clock::now() >= until) break;
      ws.wait(100ms);
      reader.take([&](const nlohmann::json& j, const dds_sample_info_t&) {
        if (count > 0 && seen >= count) return;
        std::printf("%s\n", j.dump().c_str());
        ++seen;
      });
    }
    if (seen == 0) std::fprintf(stderr, "autodrone-echo: nothing arrived on %s (domain %d)\n", std::string(info->name).c_str(), domain);
    return seen > 0 ? kOk : kFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-echo: %s\n", e.what());
    return kFailed;
  }
}
