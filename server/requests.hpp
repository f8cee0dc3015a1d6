#pragma once
// A client's request, decoded from its DDS sample. Decoding checks nothing
// but copies every field faithfully (NaN and infinities included): the world
// judges orders and areas, the session the commands' arguments.
#include "autodrone.h"
#include "autodrone/sim/scenario.hpp"

#include <cstdint>
#include <string>

namespace autodrone::server {

struct Request {
  std::string client_id;
  std::uint64_t request_id = 0;
  bool is_order = false;
  sim::OrderDef order;         // is_order
  std::string command;         // !is_order
  std::int64_t steps = 0;
  double value = 0;
  planner::Polygon polygon;
};

/// An OrderRequest sample as a request; its order is named client_id/request_id
/// unless it names itself. A negative deadline_s means none.
Request decode_order(const autodrone_msg_OrderRequest& sample);
/// A CommandRequest sample as a request.
Request decode_command(const autodrone_msg_CommandRequest& sample);

}  // namespace autodrone::server
