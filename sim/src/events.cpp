// Room: events (see events.hpp), and the event log's line format.
#include "events.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace autodrone::sim {
namespace {

constexpr const char* kEventNames[] = {
#define AUTODRONE_SIM_EVENT_NAME(name) #name,
    AUTODRONE_SIM_EVENT_TYPES(AUTODRONE_SIM_EVENT_NAME)
#undef AUTODRONE_SIM_EVENT_NAME
};

// Rounded to a thousandth: the log shows ms and mm, and its shortest form is short.
double thousandths(double v) { return std::round(v * 1000) / 1000 + 0.0; }  // + 0.0: no "-0.0"

}  // namespace

const char* to_string(EventType t) {
  const auto i = static_cast<std::size_t>(t);
  return i < std::size(kEventNames) ? kEventNames[i] : "?";
}

std::string to_json_line(const Event& e) {
  nlohmann::ordered_json j{{"t", thousandths(e.time)}, {"type", to_string(e.type)}, {"drone", e.drone},
                           {"x", thousandths(e.where.x())}, {"y", thousandths(e.where.y())}, {"z", thousandths(e.altitude)}};
  if (!e.order.empty()) j["order"] = e.order;
  if (!e.detail.empty()) j["detail"] = e.detail;
  return j.dump();
}

void emit(State& st, EventType t, int drone, const std::string& order, const std::string& detail, Vec2 where) {
  if (t == EventType::replanned) ++st.replans_by_reason[detail];
  const double z = drone >= 0 ? st.drones[static_cast<std::size_t>(drone)].view.altitude : 0.0;
  st.events.push_back({st.now, t, drone, order, detail, where, z});
}

}  // namespace autodrone::sim
