// JSON codecs of the generated types, from one field list per type: the same
// list drives printing (echo, record) and parsing (replay), so they agree.
#include "autodrone/dds/topics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace autodrone::dds {
namespace {

using json = nlohmann::json;

template <class S>
concept Sequence = requires(S s) {
  s._buffer;
  s._length;
  s._maximum;
  s._release;
};

// A field added after recordings began: a recording made before it has none,
// and reads it as 0 (the samples are zero-initialised).
struct Added {};
constexpr Added kAdded;

// Field lists. Each calls v(name, field) in IDL order.
#define FIELDS(T) template <class V> void fields(V& v, T& s)
FIELDS(autodrone_msg_Point2) { v("x", s.x); v("y", s.y); }
FIELDS(autodrone_msg_CellRun) { v("start", s.start); v("length", s.length); v("height_m", s.height_m); }
FIELDS(autodrone_msg_Base) { v("name", s.name); v("position", s.position); v("drones", s.drones); v("chargers", s.chargers); v("z", s.z, kAdded); }
FIELDS(autodrone_msg_ObstaclePolygon) { v("points", s.points); v("height_m", s.height_m); }
FIELDS(autodrone_msg_World) {
  v("scenario", s.scenario); v("version", s.version); v("width_m", s.width_m); v("height_m", s.height_m);
  v("cell_size_m", s.cell_size_m); v("width", s.width); v("height", s.height); v("blocked", s.blocked);
  v("bases", s.bases); v("layers_m", s.layers_m); v("obstacles", s.obstacles);
}
FIELDS(autodrone_msg_DroneState) {
  v("id", s.id); v("sim_time", s.sim_time); v("base", s.base); v("phase", s.phase); v("x", s.x); v("y", s.y); v("z", s.z);
  v("vx", s.vx); v("vy", s.vy); v("heading_deg", s.heading_deg); v("battery_wh", s.battery_wh);
  v("battery_fraction", s.battery_fraction); v("payload_kg", s.payload_kg); v("order", s.order); v("returning", s.returning);
  v("next_waypoint", s.next_waypoint); v("vz", s.vz);
}
FIELDS(autodrone_msg_ObstacleState) {
  v("id", s.id); v("name", s.name); v("sim_time", s.sim_time); v("position", s.position); v("velocity", s.velocity);
  v("width_m", s.width_m); v("depth_m", s.depth_m); v("height_m", s.height_m);
}
FIELDS(autodrone_msg_Plan) {
  v("drone", s.drone); v("sim_time", s.sim_time); v("leg", s.leg); v("stops", s.stops); v("goal", s.goal);
  v("to_goal", s.to_goal); v("planner_us", s.planner_us); v("leg_z", s.leg_z, kAdded);
}
FIELDS(autodrone_msg_Event) {
  v("seq", s.seq); v("time", s.time); v("type", s.type); v("drone", s.drone); v("order", s.order); v("detail", s.detail);
  v("where", s.where); v("z", s.z, kAdded);
}
FIELDS(autodrone_msg_Status) {
  v("sim_time", s.sim_time); v("steps", s.steps); v("step_hz", s.step_hz); v("real_time_factor", s.real_time_factor);
  v("speed", s.speed); v("paused", s.paused); v("finished", s.finished); v("drones", s.drones);
  v("drones_by_phase", s.drones_by_phase); v("orders", s.orders); v("pending", s.pending); v("delivered", s.delivered);
  v("rejected", s.rejected); v("collisions", s.collisions); v("separation_losses", s.separation_losses);
  v("on_time_rate", s.on_time_rate); v("deliveries_per_hour", s.deliveries_per_hour); v("planner_p99_us", s.planner_p99_us);
  v("state_samples", s.state_samples); v("state_snapshots_skipped", s.state_snapshots_skipped); v("events_queued", s.events_queued);
  v("resumed", s.resumed, kAdded); v("resumed_at", s.resumed_at, kAdded);
}
FIELDS(autodrone_msg_OrderRequest) {
  v("client_id", s.client_id); v("request_id", s.request_id); v("order_id", s.order_id); v("x", s.x); v("y", s.y);
  v("payload_kg", s.payload_kg); v("deadline_s", s.deadline_s); v("priority", s.priority); v("z", s.z, kAdded);
}
FIELDS(autodrone_msg_CommandRequest) {
  v("client_id", s.client_id); v("request_id", s.request_id); v("command", s.command); v("steps", s.steps);
  v("value", s.value); v("polygon", s.polygon); v("height_m", s.height_m);
}
FIELDS(autodrone_msg_Reply) {
  v("client_id", s.client_id); v("request_id", s.request_id); v("accepted", s.accepted); v("reason", s.reason);
  v("subject", s.subject); v("sim_time", s.sim_time);
}
FIELDS(builtin_interfaces_msg_dds__Time_) { v("sec", s.sec); v("nanosec", s.nanosec); }
FIELDS(std_msgs_msg_dds__Header_) { v("stamp", s.stamp); v("frame_id", s.frame_id); }
FIELDS(geometry_msgs_msg_dds__Point_) { v("x", s.x); v("y", s.y); v("z", s.z); }
FIELDS(geometry_msgs_msg_dds__Quaternion_) { v("x", s.x); v("y", s.y); v("z", s.z); v("w", s.w); }
FIELDS(geometry_msgs_msg_dds__Pose_) { v("position", s.position); v("orientation", s.orientation); }
FIELDS(geometry_msgs_msg_dds__PoseArray_) { v("header", s.header); v("poses", s.poses); }
FIELDS(nav_msgs_msg_dds__MapMetaData_) {
  v("map_load_time", s.map_load_time); v("resolution", s.resolution); v("width", s.width); v("height", s.height);
  v("origin", s.origin);
}
FIELDS(nav_msgs_msg_dds__OccupancyGrid_) { v("header", s.header); v("info", s.info); v("data", s.data); }
FIELDS(rosgraph_msgs_msg_dds__Clock_) { v("clock", s.clock); }
#undef FIELDS


json number(double d) {
  // JSON has no NaN or infinity: they print as null (and parse back as NaN).
  return std::isfinite(d) ? json(d) : json(nullptr);
}

struct Printer {
  json out = json::object();
  template <class F>
  void operator()(const char* name, F& f) { out[name] = value(f); }
  template <class F>
  void operator()(const char* name, F& f, Added) { out[name] = value(f); }

  template <class F>
  static json value(F& f) {
    if constexpr (std::is_same_v<F, char*>) return f ? json(f) : json("");
    else if constexpr (std::is_same_v<F, bool>) return json(f);
    else if constexpr (std::is_same_v<F, autodrone_msg_Phase>)
      return json(static_cast<unsigned>(f) < kPhaseNames.size() ? std::string(kPhaseNames[f]) : std::string("unknown"));
    else if constexpr (std::is_floating_point_v<F>) return number(static_cast<double>(f));
    else if constexpr (std::is_integral_v<F>) return json(f);
    else if constexpr (std::is_array_v<F>) {
      json a = json::array();
      for (auto& e : f) a.push_back(value(e));
      return a;
    } else if constexpr (Sequence<F>) {
      json a = json::array();
      for (uint32_t i = 0; i < f._length; ++i) a.push_back(value(f._buffer[i]));
      return a;
    } else {
      Printer p;
      fields(p, f);
      return std::move(p.out);
    }
  }
};

struct Parser {
  const json& in;
  std::string path;
  template <class F>
  void operator()(const char* name, F& f) {
    const std::string where = path.empty() ? name : path + "." + name;
    auto it = in.find(name);
    if (it == in.end()) throw std::runtime_error(where + ": missing");
    parse(*it, f, where);
  }
  template <class F>
  void operator()(const char* name, F& f, Added) {
    if (in.contains(name)) (*this)(name, f);
  }

  template <class F>
  static void parse(const json& j, F& f, const std::string& where) {
    auto fail = [&](const char* what) { throw std::runtime_error(where + ": " + what); };
    if constexpr (std::is_same_v<F, char*>) {
      if (!j.is_string()) fail("expected a string");
      f = dds_string_dup(j.get_ref<const std::string&>().c_str());
    } else if constexpr (std::is_same_v<F, bool>) {
      if (!j.is_boolean()) fail("expected true or false");
      f = j.get<bool>();
    } else if constexpr (std::is_same_v<F, autodrone_msg_Phase>) {
      if (!j.is_string()) fail("expected a phase name");
      for (unsigned k = 0; k < kPhaseNames.size(); ++k)
        if (j.get_ref<const std::string&>() == kPhaseNames[k]) { f = static_cast<autodrone_msg_Phase>(k); return; }
      fail("unknown phase");
    } else if constexpr (std::is_floating_point_v<F>) {
      if (j.is_null()) f = std::numeric_limits<F>::quiet_NaN();
      else if (j.is_number()) f = j.get<F>();
      else fail("expected a number");
    } else if constexpr (std::is_integral_v<F>) {
      if (!j.is_number_integer()) fail("expected an integer");
      f = j.get<F>();
    } else if constexpr (std::is_array_v<F>) {
      if (!j.is_array() || j.size() != std::extent_v<F>) fail("expected an array of fixed length");
      for (std::size_t i = 0; i < std::extent_v<F>; ++i) parse(j[i], f[i], where + "[" + std::to_string(i) + "]");
    } else if constexpr (Sequence<F>) {
      if (!j.is_array()) fail("expected an array");
      using E = std::remove_pointer_t<decltype(f._buffer)>;
      const auto n = static_cast<uint32_t>(j.size());
      f._buffer = n ? static_cast<E*>(dds_alloc(n * sizeof(E))) : nullptr;  // dds_alloc zeroes
      f._maximum = f._length = n;
      f._release = true;
      for (uint32_t i = 0; i < n; ++i) parse(j[i], f._buffer[i], where + "[" + std::to_string(i) + "]");
    } else {
      if (!j.is_object()) fail("expected an object");
      Parser p{j, where};
      fields(p, f);
    }
  }
};

// JSON Schema of what Printer makes, from the same field lists.
struct SchemaMaker {
  json properties = json::object();
  json required = json::array();
  template <class F>
  void operator()(const char* name, F&) {
    properties[name] = of<F>();
    required.push_back(name);
  }
  template <class F>
  void operator()(const char* name, F&, Added) { properties[name] = of<F>(); }  // absent in older recordings

  template <class F>
  static json of() {
    if constexpr (std::is_same_v<F, char*>) return {{"type", "string"}};
    else if constexpr (std::is_same_v<F, bool>) return {{"type", "boolean"}};
    else if constexpr (std::is_same_v<F, autodrone_msg_Phase>) return {{"type", "string"}, {"enum", kPhaseNames}};
    else if constexpr (std::is_floating_point_v<F>) return {{"type", json::array({"number", "null"})}};  // null: not finite
    else if constexpr (std::is_integral_v<F>) return {{"type", "integer"}};
    else if constexpr (std::is_array_v<F>)
      return {{"type", "array"}, {"items", of<std::remove_extent_t<F>>()}, {"minItems", std::extent_v<F>}, {"maxItems", std::extent_v<F>}};
    else if constexpr (Sequence<F>) return {{"type", "array"}, {"items", of<std::remove_pointer_t<decltype(F{}._buffer)>>()}};
    else {
      SchemaMaker m;
      F probe{};
      fields(m, probe);
      return {{"type", "object"}, {"properties", std::move(m.properties)}, {"required", std::move(m.required)}};
    }
  }
};

// Plain CDR (XCDR1, little-endian) of the ROS 2 types, all @final: fields in
// order, each primitive aligned to its size (at most 8) from the end of the
// 4-byte encapsulation header, strings as a length with the NUL counted,
// sequences as a count and their elements.
struct CdrParser {
  const char* base;
  const char* at;
  const char* end;
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error("CDR at byte " + std::to_string(4 + (at - base)) + ": " + why); }
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end - at) < n) fail("truncated");
  }
  template <class P>
  P prim() {
    const std::size_t a = std::min<std::size_t>(sizeof(P), 8), pad = (a - static_cast<std::size_t>(at - base) % a) % a;
    need(pad + sizeof(P));
    at += pad;
    P v;
    std::memcpy(&v, at, sizeof(P));
    at += sizeof(P);
    return v;
  }
  template <class F>
  void operator()(const char*, F& f) { read(f); }
  template <class F>
  void operator()(const char*, F& f, Added) { read(f); }
  template <class F>
  void read(F& f) {
    if constexpr (std::is_same_v<F, char*>) {
      const auto n = prim<std::uint32_t>();
      if (n == 0) fail("a string without its NUL");
      need(n);
      if (at[n - 1] != '\0') fail("a string not ended by NUL");
      f = dds_string_dup(at);
      at += n;
    } else if constexpr (std::is_same_v<F, bool>) {
      f = prim<std::uint8_t>() != 0;
    } else if constexpr (std::is_arithmetic_v<F>) {
      f = prim<F>();
    } else if constexpr (std::is_enum_v<F>) {
      f = static_cast<F>(prim<std::uint32_t>());
    } else if constexpr (std::is_array_v<F>) {
      for (auto& e : f) read(e);
    } else if constexpr (Sequence<F>) {
      using E = std::remove_pointer_t<decltype(f._buffer)>;
      const auto n = prim<std::uint32_t>();
      if (n > static_cast<std::size_t>(end - at)) fail("a sequence longer than the sample");  // each element takes a byte at least
      f._buffer = n ? static_cast<E*>(dds_alloc(n * sizeof(E))) : nullptr;
      f._maximum = f._length = n;
      f._release = true;
      for (std::uint32_t i = 0; i < n; ++i) read(f._buffer[i]);
    } else {
      fields(*this, f);
    }
  }
};

template <class T>
void erased_from_cdr(std::string_view bytes, void* s) {
  if (bytes.size() < 4) throw std::runtime_error("CDR: shorter than its 4-byte header");
  if (bytes[0] != 0 || bytes[1] != 1) throw std::runtime_error("CDR: not little-endian plain CDR (encapsulation " + std::to_string(bytes[0]) + "," + std::to_string(bytes[1]) + ")");
  CdrParser p{bytes.data() + 4, bytes.data() + 4, bytes.data() + bytes.size()};
  p.read(*static_cast<T*>(s));
}

template <class T>
json erased_schema() {
  json s = SchemaMaker::of<T>();
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return s;
}

template <class T>
json erased_to_json(const void* s) {
  return to_json(*static_cast<const T*>(s));
}
template <class T>
void erased_from_json(const json& j, void* s) {
  from_json(j, *static_cast<T*>(s));
}

#define TOPIC(name, short_name, T, profile, depth, from_clients, ros2_type)                                                      \
  TopicInfo{name, short_name, &T##_desc, Profile::profile, depth, from_clients, &erased_to_json<T>, &erased_from_json<T>, &erased_schema<T>, \
            ros2_type, std::string_view(ros2_type).empty() ? nullptr : &erased_from_cdr<T>}

const TopicInfo kTopics[] = {
    TOPIC(kWorldTopic, "world", autodrone_msg_World, latched, 1, false, ""),
    TOPIC(kDroneStateTopic, "drone_state", autodrone_msg_DroneState, sensor_data, 1, false, ""),
    TOPIC(kObstacleStateTopic, "obstacle_state", autodrone_msg_ObstacleState, sensor_data, 1, false, ""),
    TOPIC(kPlanTopic, "plan", autodrone_msg_Plan, latched, 1, false, ""),
    TOPIC(kEventTopic, "event", autodrone_msg_Event, reliable_keep_all, kEventHistory, false, ""),
    TOPIC(kStatusTopic, "status", autodrone_msg_Status, latched, 1, false, ""),
    TOPIC(kReplyTopic, "reply", autodrone_msg_Reply, reliable_keep_all, 4096, false, ""),
    TOPIC(kMapTopic, "map", nav_msgs_msg_dds__OccupancyGrid_, latched, 1, false, "nav_msgs/msg/OccupancyGrid"),
    TOPIC(kPosesTopic, "drones/poses", geometry_msgs_msg_dds__PoseArray_, sensor_data, 1, false, "geometry_msgs/msg/PoseArray"),
    TOPIC(kClockTopic, "clock", rosgraph_msgs_msg_dds__Clock_, sensor_data, 1, false, "rosgraph_msgs/msg/Clock"),
    TOPIC(kOrderRequestTopic, "order_request", autodrone_msg_OrderRequest, reliable_keep_all, 4096, true, ""),
    TOPIC(kCommandRequestTopic, "command_request", autodrone_msg_CommandRequest, reliable_keep_all, 4096, true, ""),
};
#undef TOPIC

}  // namespace

template <class T>
json to_json(const T& sample) {
  return Printer::value(const_cast<T&>(sample));  // the printer only reads
}
template <class T>
void from_json(const json& j, T& sample) {
  Parser::parse(j, sample, "");
}

#define INSTANTIATE(T) \
  template json to_json<T>(const T&); \
  template void from_json<T>(const json&, T&);
INSTANTIATE(autodrone_msg_World)
INSTANTIATE(autodrone_msg_DroneState)
INSTANTIATE(autodrone_msg_ObstacleState)
INSTANTIATE(autodrone_msg_Plan)
INSTANTIATE(autodrone_msg_Event)
INSTANTIATE(autodrone_msg_Status)
INSTANTIATE(autodrone_msg_OrderRequest)
INSTANTIATE(autodrone_msg_CommandRequest)
INSTANTIATE(autodrone_msg_Reply)
INSTANTIATE(nav_msgs_msg_dds__OccupancyGrid_)
INSTANTIATE(geometry_msgs_msg_dds__PoseArray_)
INSTANTIATE(rosgraph_msgs_msg_dds__Clock_)
#undef INSTANTIATE

std::span<const TopicInfo> topics() { return kTopics; }

const TopicInfo* find_topic(std::string_view name) {
  for (const TopicInfo& t : kTopics)
    if (t.name == name || t.short_name == name || (name.size() > 1 && name[0] == '/' && t.name.substr(3) == name.substr(1) && t.name.starts_with("rt/")))
      return &t;
  return nullptr;
}

Qos qos_for(const TopicInfo& t) {
  switch (t.profile) {
    case Profile::latched: return Qos::latched(t.depth);
    case Profile::sensor_data: return Qos::sensor_data(t.depth);
    case Profile::reliable_keep_all: return Qos::reliable_keep_all(t.depth);
    case Profile::reliable: return Qos::reliable(t.depth);
  }
  return Qos::reliable(1);
}

}  // namespace autodrone::dds
