// Room: events (see events.hpp), and the event log's line format.
#include "events.hpp"

#include <cstdio>

namespace autodrone::sim {
namespace {

constexpr const char* kEventNames[] = {
#define AUTODRONE_SIM_EVENT_NAME(name) #name,
    AUTODRONE_SIM_EVENT_TYPES(AUTODRONE_SIM_EVENT_NAME)
#undef AUTODRONE_SIM_EVENT_NAME
};

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') { out += '\\'; out += c; }
    else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); out += b; }
    else out += c;
  }
  return out;
}

}  // namespace

const char* to_string(EventType t) {
  const auto i = static_cast<std::size_t>(t);
  return i < std::size(kEventNames) ? kEventNames[i] : "?";
}

std::string to_json_line(const Event& e) {
  char head[160];
  std::snprintf(head, sizeof head, "{\"t\":%.3f,\"type\":\"%s\",\"drone\":%d,\"x\":%.3f,\"y\":%.3f", e.time, to_string(e.type), e.drone,
                e.where.x(), e.where.y());
  std::string s = head;
  if (!e.order.empty()) s += ",\"order\":\"" + json_escape(e.order) + "\"";
  if (!e.detail.empty()) s += ",\"detail\":\"" + json_escape(e.detail) + "\"";
  s += "}";
  return s;
}

void emit(State& st, EventType t, int drone, const std::string& order, const std::string& detail, Vec2 where) {
  if (t == EventType::replanned) ++st.replans_by_reason[detail];
  st.events.push_back({st.now, t, drone, order, detail, where});
}

}  // namespace autodrone::sim
