#pragma once
// Every topic AutoDrone publishes or reads: its name, type and QoS, in one
// table, so the server, the clients, the recorder and the replayer agree.
// docs/dds.md explains each.

#include "autodrone.h"
#include "ros2.h"
#include "autodrone/dds/dds.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <span>
#include <string_view>

namespace autodrone::dds {

/// QoS profiles of the topics (see Qos).
enum class Profile { latched, sensor_data, reliable_keep_all, reliable };

/// A topic of the AutoDrone system, with type-erased sample <-> JSON codecs.
struct TopicInfo {
  std::string_view name;        ///< DDS topic name, e.g. "autodrone/drone_state", "rt/map"
  std::string_view short_name;  ///< e.g. "drone_state", "map"
  const dds_topic_descriptor_t* descriptor;
  Profile profile;
  int32_t depth;                ///< keep-last depth, or max_samples for keep-all
  bool from_clients;            ///< written by clients and read by the server
  /// The sample as JSON (strings, numbers, arrays; enums by name).
  nlohmann::json (*to_json)(const void* sample);
  /// Fills a zeroed sample from JSON (throws std::runtime_error naming the
  /// field); free with dds_sample_free(sample, descriptor, DDS_FREE_CONTENTS).
  void (*from_json)(const nlohmann::json& j, void* sample);
  /// A JSON Schema (draft 2020-12) of the JSON that to_json makes, from the same field list.
  nlohmann::json (*json_schema)();
  /// For the ROS 2 topics, the ROS type ("nav_msgs/msg/OccupancyGrid"); empty for AutoDrone's own.
  std::string_view ros2_type;
  /// For the ROS 2 topics: fills a zeroed sample from its serialized form as
  /// DDS and rosbag2 hold it (the 4-byte CDR header, then little-endian
  /// XCDR1 of the @final type); throws std::runtime_error naming the offset.
  /// nullptr for AutoDrone's own topics. Free as after from_json.
  void (*from_cdr)(std::string_view bytes, void* sample);
};

/// A ROS 2 type's full message definition as rosbag2 stores it in MCAP
/// (encoding "ros2msg"): the type's .msg text, then each type it uses after a
/// line of 80 '=' and "MSG: package/Type". Empty for a type it does not know.
std::string ros2_msg_definition(std::string_view ros2_type);

/// All topics, in a fixed order.
std::span<const TopicInfo> topics();
/// A topic by DDS name or short name; nullptr if unknown.
const TopicInfo* find_topic(std::string_view name);
/// The QoS of a topic's readers and writers (they are the same profile).
Qos qos_for(const TopicInfo& t);

// Topic names (the table's entries).
inline constexpr const char* kWorldTopic = "autodrone/world";
inline constexpr const char* kDroneStateTopic = "autodrone/drone_state";
inline constexpr const char* kObstacleStateTopic = "autodrone/obstacle_state";
inline constexpr const char* kPlanTopic = "autodrone/plan";
inline constexpr const char* kEventTopic = "autodrone/event";
inline constexpr const char* kStatusTopic = "autodrone/status";
inline constexpr const char* kOrderRequestTopic = "autodrone/order_request";
inline constexpr const char* kCommandRequestTopic = "autodrone/command_request";
inline constexpr const char* kReplyTopic = "autodrone/reply";
inline constexpr const char* kMapTopic = "rt/map";                 ///< nav_msgs/OccupancyGrid
inline constexpr const char* kPosesTopic = "rt/drones/poses";      ///< geometry_msgs/PoseArray
inline constexpr const char* kClockTopic = "rt/clock";             ///< rosgraph_msgs/Clock

/// Events are kept (keep-all) up to this many unacknowledged samples per writer.
inline constexpr int32_t kEventHistory = 65536;

/// The JSON codec of one generated type.
template <class T>
nlohmann::json to_json(const T& sample);
template <class T>
void from_json(const nlohmann::json& j, T& sample);

/// The names of the IDL's Phase values ("idle", "cruise", ...), indexed by
/// value, as the simulation spells them: the server checks this list, the
/// enum's values and Status.drones_by_phase against the simulation's phase
/// list at compile time (server/phase_check.cpp).
inline constexpr std::array<std::string_view, 11> kPhaseNames{"idle",    "charging", "takeoff", "perceive", "cruise",      "descend",
                                                              "deliver", "climb",    "land",    "failed",   "change_layer"};

}  // namespace autodrone::dds
