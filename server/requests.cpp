#include "requests.hpp"

#include <cmath>

namespace autodrone::server {
namespace {
std::string str(const char* s) { return s ? std::string(s) : std::string(); }
}  // namespace

Request decode_order(const autodrone_msg_OrderRequest& s) {
  Request r;
  r.client_id = str(s.client_id);
  r.request_id = s.request_id;
  r.is_order = true;
  r.order.id = s.order_id && *s.order_id ? std::string(s.order_id) : r.client_id + "/" + std::to_string(s.request_id);
  r.order.destination = planner::Vec2(s.x, s.y);
  r.order.altitude = s.z;  // checked by the world (finite, >= 0, at or above the roof there)
  r.order.payload = s.payload_kg;
  r.order.priority = s.priority;
  // A negative deadline_s means none; anything else (NaN and infinities included) is a deadline for the world to judge.
  if (!(s.deadline_s < 0) || std::isinf(s.deadline_s)) r.order.deadline = s.deadline_s;
  return r;
}

Request decode_command(const autodrone_msg_CommandRequest& s) {
  Request r;
  r.client_id = str(s.client_id);
  r.request_id = s.request_id;
  r.command = str(s.command);
  r.steps = s.steps;
  r.value = s.value;
  for (uint32_t i = 0; i < s.polygon._length && s.polygon._buffer; ++i) r.polygon.points.emplace_back(s.polygon._buffer[i].x, s.polygon._buffer[i].y);
  r.polygon.height_m = s.height_m;
  return r;
}

}  // namespace autodrone::server
