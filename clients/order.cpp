// autodrone-order --to X,Y[,Z]: submits a delivery order and prints the server's
// reply. Exit 0 if accepted, 1 if rejected or no answer, 2 on a usage error.
#include "autodrone/dds/secure_option.hpp"
#include "common.hpp"

int main(int argc, char** argv) {
  using namespace autodrone::clients;
  CLI::App app{"Submit a delivery order to an AutoDrone server"};
  std::string to, id;
  double payload = 0.5, deadline = -1, timeout = 10;
  int priority = 0, domain = 0;
  app.add_option("--to", to, "destination X,Y or X,Y,Z in metres (world frame, origin at the map's lower-left corner; Z: the drop point's altitude, on a roof at or above it)")->required();
  app.add_option("--payload", payload, "payload, kg");
  app.add_option("--id", id, "order id (default: the server names it client/request)");
  app.add_option("--deadline", deadline, "deadline, absolute sim time in s");
  app.add_option("--priority", priority, "priority (higher first)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  autodrone::dds::add_secure_option(app);
  app.add_option("--timeout", timeout, "seconds to wait for the server")->check(CLI::PositiveNumber);
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  double x = 0, y = 0;
  double z = 0;
  if (!parse_point_at_altitude(to, x, y, z)) {
    std::fprintf(stderr, "autodrone-order: --to: expected X,Y or X,Y,Z, got '%s'\n", to.c_str());
    return kUsage;
  }
  try {
    return request<autodrone_msg_OrderRequest>(
        static_cast<dds_domainid_t>(domain), autodrone_msg_OrderRequest_desc, dds::kOrderRequestTopic, "autodrone-order",
        [&](autodrone_msg_OrderRequest& r) {
          r.order_id = const_cast<char*>(id.c_str());
          r.x = x;
          r.y = y;
          r.payload_kg = payload;
          r.deadline_s = deadline;
          r.priority = priority;
          r.z = z;
        },
        std::chrono::milliseconds(static_cast<long>(timeout * 1000)));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-order: %s\n", e.what());
    return kFailed;
  }
}
