// autodrone-ctl COMMAND [ARGS]: controls a running server and prints its reply.
//   pause | resume | step N | speed X (0 = as fast as possible) | stop
//   add-obstacle X,Y X,Y X,Y ... [--height H] | remove-obstacle X,Y X,Y X,Y ...
// Any other word is sent as it is, for the server to judge.
// Exit 0 if accepted, 1 if rejected or no answer, 2 on a usage error.
#include "autodrone/dds/secure_option.hpp"
#include "common.hpp"

#include <vector>

int main(int argc, char** argv) {
  using namespace autodrone::clients;
  CLI::App app{"Control a running AutoDrone server"};
  std::string command;
  std::vector<std::string> args;
  double height = 1e9, timeout = 10;
  int domain = 0;
  app.add_option("command", command, "pause, resume, step N, speed X, stop, add-obstacle P P P..., remove-obstacle P P P...")->required();
  app.add_option("args", args, "the command's arguments");
  app.add_option("--height", height, "obstacle height, m (add-obstacle)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  autodrone::dds::add_secure_option(app);
  app.add_option("--timeout", timeout, "seconds to wait for the server")->check(CLI::PositiveNumber);
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;

  std::string wire = command;
  long long steps = 0;
  double value = 0;
  std::vector<autodrone_msg_Point2> polygon;
  auto usage = [&](const std::string& why) {
    std::fprintf(stderr, "autodrone-ctl: %s: %s\n", command.c_str(), why.c_str());
    return kUsage;
  };
  try {
    if (command == "step") {
      if (args.size() != 1) return usage("expected the number of steps");
      steps = std::stoll(args[0]);
    } else if (command == "speed") {
      if (args.size() != 1) return usage("expected a real-time factor (0 = as fast as possible)");
      value = std::stod(args[0]);
    } else if (command == "add-obstacle" || command == "remove-obstacle") {
      wire = command == "add-obstacle" ? "add_obstacle" : "remove_obstacle";
      for (const std::string& a : args) {
        double x, y;
        if (!parse_point(a, x, y)) return usage("expected points X,Y, got '" + a + "'");
        polygon.push_back({x, y});
      }
    } else if ((command == "pause" || command == "resume" || command == "stop") && !args.empty()) {
      return usage("takes no arguments");
    }
  } catch (const std::exception&) {
    return usage("'" + args[0] + "' is not a number");
  }
  try {
    return request<autodrone_msg_CommandRequest>(
        static_cast<dds_domainid_t>(domain), autodrone_msg_CommandRequest_desc, dds::kCommandRequestTopic, "autodrone-ctl",
        [&](autodrone_msg_CommandRequest& r) {
          r.command = const_cast<char*>(wire.c_str());
          r.steps = steps;
          r.value = value;
          r.polygon._buffer = polygon.data();
          r.polygon._length = r.polygon._maximum = static_cast<uint32_t>(polygon.size());
          r.height_m = height;
        },
        std::chrono::milliseconds(static_cast<long>(timeout * 1000)));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-ctl: %s\n", e.what());
    return kFailed;
  }
}
