// autodrone-top: a live terminal summary of a running server: the fleet by
// phase, orders, the real-time factor and the latest events. Refreshes once a
// second; --iterations N stops after N refreshes. Exit 0 if a Status arrived,
// 1 if none did, 2 on a usage error.
#include "autodrone/dds/secure_option.hpp"
#include "common.hpp"

#include <unistd.h>

#include <deque>
#include <map>

int main(int argc, char** argv) {
  using namespace autodrone::clients;
  CLI::App app{"Live summary of an AutoDrone server"};
  int domain = 0, iterations = 0, events_shown = 10;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  autodrone::dds::add_secure_option(app);
  app.add_option("--iterations", iterations, "refreshes before exiting (default: until Ctrl-C)")->check(CLI::PositiveNumber);
  app.add_option("--events", events_shown, "latest events shown")->check(CLI::NonNegativeNumber);
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  install_stop_signals();
  const bool tty = isatty(STDOUT_FILENO);
  try {
    dds::Participant p(static_cast<dds_domainid_t>(domain));
    dds::Topic<autodrone_msg_Status> st(p, autodrone_msg_Status_desc, dds::kStatusTopic);
    dds::Topic<autodrone_msg_Event> ev(p, autodrone_msg_Event_desc, dds::kEventTopic);
    dds::Reader<autodrone_msg_Status> status(p, st, dds::qos_for(*dds::find_topic(dds::kStatusTopic)));
    dds::Reader<autodrone_msg_Event> events(p, ev, dds::qos_for(*dds::find_topic(dds::kEventTopic)));
    std::optional<nlohmann::json> last;
    std::deque<std::string> latest;
    std::map<std::string, long> counts;
    for (int it = 0; !stop_requested() && (iterations == 0 || it < iterations); ++it) {
      const auto next = std::chrono::steady_clock::now() + 1s;
      while (!stop_requested() && std::chrono::steady_clock::now() < next) {
        status.wait(100ms);
        status.take([&](const autodrone_msg_Status& s, const dds_sample_info_t&) { last = dds::to_json(s); });
        events.take([&](const autodrone_msg_Event& e, const dds_sample_info_t&) {
          ++counts[e.type];
          char buf[256];
          std::snprintf(buf, sizeof buf, "%9.1f s  %-16s drone %-4d %s %s", e.time, e.type, e.drone, e.order, e.detail);
          latest.push_back(buf);
          while (latest.size() > static_cast<std::size_t>(events_shown)) latest.pop_front();
        });
      }
      if (tty) std::printf("\033[H\033[2J");
      if (!last) {
        std::printf("autodrone-top: waiting for a server on domain %d ...\n", domain);
      } else {
        const nlohmann::json& s = *last;
        std::printf("sim %.1f s  x%.1f (asked %s)  %s  steps %llu\n", s["sim_time"].get<double>(), s["real_time_factor"].get<double>(),
                    s["speed"].get<double>() == 0 ? "fast" : s["speed"].dump().c_str(),
                    s["finished"].get<bool>() ? "FINISHED" : s["paused"].get<bool>() ? "PAUSED" : "running", s["steps"].get<unsigned long long>());
        std::printf("fleet %d:", s["drones"].get<int>());
        for (std::size_t k = 0; k < autodrone::dds::kPhaseNames.size(); ++k)
          if (s["drones_by_phase"][k].get<int>() > 0) std::printf("  %s %d", autodrone::dds::kPhaseNames[k].data(), s["drones_by_phase"][k].get<int>());
        std::printf("\norders %d: pending %d  delivered %d  rejected %d   on time %.0f %%   %.1f deliveries/h\n", s["orders"].get<int>(),
                    s["pending"].get<int>(), s["delivered"].get<int>(), s["rejected"].get<int>(), 100 * s["on_time_rate"].get<double>(),
                    s["deliveries_per_hour"].get<double>());
        std::printf("collisions %d  separation losses %d  planner p99 %.0f us\n", s["collisions"].get<int>(), s["separation_losses"].get<int>(),
                    s["planner_p99_us"].get<double>());
        std::printf("latest events:\n");
        for (const std::string& l : latest) std::printf("  %s\n", l.c_str());
      }
      std::fflush(stdout);
    }
    return last ? kOk : kFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-top: %s\n", e.what());
    return kFailed;
  }
}
