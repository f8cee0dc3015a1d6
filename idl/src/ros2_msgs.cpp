// The ROS 2 message definitions of the rt/ topics, as rosidl ships them
// (Humble/Jazzy: builtin_interfaces/msg/Time.msg, std_msgs/msg/Header.msg,
// geometry_msgs/msg/{Point,Quaternion,Pose,PoseArray}.msg,
// nav_msgs/msg/{MapMetaData,OccupancyGrid}.msg, rosgraph_msgs/msg/Clock.msg;
// comments left out), joined the way rosbag2 writes them into MCAP.
#include "autodrone/dds/topics.hpp"

#include <map>
#include <string>
#include <vector>

namespace autodrone::dds {
namespace {

struct MsgDef {
  const char* text;
  std::vector<std::string> uses;  // every type it needs, depth first, each once
};

const std::map<std::string, MsgDef, std::less<>>& definitions() {
  static const std::map<std::string, MsgDef, std::less<>> defs{
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"geometry_msgs/msg/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/msg/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n", {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/PoseArray",
       {"std_msgs/Header header\ngeometry_msgs/Pose[] poses\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose", "geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"nav_msgs/msg/MapMetaData",
       {"builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
        {"builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose", "geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"nav_msgs/msg/OccupancyGrid",
       {"std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "nav_msgs/msg/MapMetaData", "geometry_msgs/msg/Pose", "geometry_msgs/msg/Point",
         "geometry_msgs/msg/Quaternion"}}},
      {"rosgraph_msgs/msg/Clock", {"builtin_interfaces/Time clock\n", {"builtin_interfaces/msg/Time"}}},
  };
  return defs;
}

}  // namespace

std::string ros2_msg_definition(std::string_view ros2_type) {
  const auto& defs = definitions();
  const auto it = defs.find(ros2_type);
  if (it == defs.end()) return {};
  std::string out = it->second.text;
  for (const std::string& dep : it->second.uses) {
    // "pkg/msg/Type" is named "pkg/Type" after MSG:, as rosbag2 does.
    const std::string short_name = dep.substr(0, dep.find('/')) + dep.substr(dep.rfind('/'));
    out += std::string(80, '=') + "\nMSG: " + short_name + "\n" + defs.at(dep).text;
  }
  return out;
}

}  // namespace autodrone::dds
