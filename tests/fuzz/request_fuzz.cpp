// Requests from clients: an OrderRequest or CommandRequest sample with any
// field values (NaN, infinities, huge strings, odd polygons) is decoded and
// handed to a small world (24 x 24 cells, to keep the campaign fast), which accepts it or says why not, and runs on.
#include "requests.hpp"

#include "autodrone/sim/world.hpp"

#include "fuzz_common.hpp"

#include <memory>
#include <vector>

namespace {

const char* kWorld = R"(
name: fuzz-requests
world: {width: 48, height: 48, cell: 2}
map:
  polygons:
    - {box: [20, 20, 30, 30], height: 100}
    - {box: [8, 20, 13, 25], height: 20}
bases:
  - {name: home, position: [5, 5], drones: 2}
perception: {radius: 20, time: 1}
layers: [30]
)";

double any_double(autodrone::fuzz::Bytes& in) {
  switch (in.take<std::uint8_t>() % 4) {
    case 0: return in.take<double>();  // any bits: NaN, infinities, subnormals
    case 1: return in.in(-10, 60);
    default: return in.take<std::uint16_t>() / 1000.0;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static autodrone::sim::ScenarioDef def = autodrone::sim::parse_scenario(kWorld, "fuzz-world.yaml", ".");
  static auto world = std::make_unique<autodrone::sim::World>(def);
  static int inputs = 0;
  if (++inputs % 500 == 0) world = std::make_unique<autodrone::sim::World>(def);  // keep the world small
  autodrone::fuzz::Bytes in(data, size);
  while (in.left() > 0) {
    const std::string client = in.text(64), id = in.text(300), command = in.text(32);
    if (in.take<std::uint8_t>() % 2) {
      autodrone_msg_OrderRequest s{};
      s.client_id = const_cast<char*>(client.c_str());
      s.request_id = in.take<std::uint64_t>();
      s.order_id = const_cast<char*>(id.c_str());
      s.x = any_double(in), s.y = any_double(in), s.z = any_double(in);
      s.payload_kg = any_double(in), s.deadline_s = any_double(in);
      s.priority = in.take<std::int32_t>();
      const autodrone::server::Request r = autodrone::server::decode_order(s);
      autodrone::fuzz::require(r.is_order && !r.order.id.empty(), "an order without its id");
      const autodrone::sim::SubmitResult res = world->submit(r.order);
      autodrone::fuzz::require(res.accepted || !res.reason.empty(), "an order refused without a reason");
    } else {
      std::vector<autodrone_msg_Point2> pts(static_cast<std::size_t>(in.in(0, 12)));
      for (auto& p : pts) p = {any_double(in), any_double(in)};
      autodrone_msg_CommandRequest s{};
      s.client_id = const_cast<char*>(client.c_str());
      s.command = const_cast<char*>(command.c_str());
      s.steps = in.take<std::int64_t>();
      s.value = any_double(in);
      s.polygon._buffer = pts.data();
      s.polygon._length = s.polygon._maximum = static_cast<std::uint32_t>(pts.size());
      s.height_m = any_double(in);
      const autodrone::server::Request r = autodrone::server::decode_command(s);
      autodrone::fuzz::require(r.polygon.points.size() == pts.size(), "the polygon lost points");
      if (r.command == "add_obstacle" || r.command == "remove_obstacle" || in.take<std::uint8_t>() % 4 == 0) {
        const autodrone::sim::SubmitResult res = world->change_area(r.polygon, r.command != "remove_obstacle", "fuzz");
        autodrone::fuzz::require(res.accepted || !res.reason.empty(), "an area refused without a reason");
      }
    }
    world->step();
  }
  return 0;
}
