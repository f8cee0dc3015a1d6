// autodrone-record FILE [--format jsonl|mcap]: records every AutoDrone topic.
//   jsonl: JSON lines {"t": receive time in s since the start, "topic": DDS name, "sample": {...}}, after a header line.
//   mcap:  the container of rosbag2 and Foxglove (profile "ros2"): the ROS 2 topics (/map, /drones/poses, /clock)
//          as CDR with their ros2msg schemas, AutoDrone's own (/autodrone/...) as JSON with JSON Schemas;
//          log times are the receive times, publish times the writers' source timestamps (ns since the epoch).
// The format follows FILE's extension (.mcap or anything else) unless --format says.
// Stops after --duration s or on Ctrl-C. Exit 0 if anything was recorded, 1 if nothing arrived, 2 on a usage error.
#include "autodrone/dds/secure_option.hpp"
#include "common.hpp"

#include "autodrone/mcap/mcap.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

namespace {

using namespace autodrone::clients;

// rosbag2's QoS of a topic, as it writes it into a channel's metadata.
std::string offered_qos(const dds::TopicInfo& t) {
  const bool reliable = t.profile != dds::Profile::sensor_data, latched = t.profile == dds::Profile::latched;
  return std::string("- history: ") + (t.profile == dds::Profile::reliable_keep_all ? "2" : "1") + "\n  depth: " + std::to_string(t.depth) +
         "\n  reliability: " + (reliable ? "1" : "2") + "\n  durability: " + (latched ? "1" : "2") +
         "\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n"
         "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n  avoid_ros_namespace_conventions: false";
}

// The ROS name of a topic in the recording: rt/map -> /map, autodrone/world -> /autodrone/world.
std::string mcap_topic(std::string_view dds_name) {
  return "/" + std::string(dds_name.substr(0, 3) == "rt/" ? dds_name.substr(3) : dds_name);
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Record every AutoDrone topic"};
  std::string file, format;
  double duration = 0;
  int domain = 0;
  app.add_option("file", file, "output file (.jsonl: JSON lines; .mcap: MCAP)")->required();
  app.add_option("--format", format, "jsonl or mcap (default: by FILE's extension)")->check(CLI::IsMember({"jsonl", "mcap"}));
  app.add_option("--duration", duration, "seconds to record (default: until Ctrl-C)")->check(CLI::PositiveNumber);
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  autodrone::dds::add_secure_option(app);
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (format.empty()) format = std::filesystem::path(file).extension() == ".mcap" ? "mcap" : "jsonl";
  const bool mcap = format == "mcap";
  std::ofstream out;
  std::unique_ptr<autodrone::mcap::Writer> bag;
  try {
    if (mcap) bag = std::make_unique<autodrone::mcap::Writer>(file, "ros2", "autodrone-record");
    else out.open(file);
  } catch (const autodrone::mcap::Error& e) {
    std::fprintf(stderr, "autodrone-record: %s\n", e.what());
    return kUsage;
  }
  if (!mcap && !out) {
    std::fprintf(stderr, "autodrone-record: %s: cannot write\n", file.c_str());
    return kUsage;
  }
  install_stop_signals();
  try {
    dds::Participant p(static_cast<dds_domainid_t>(domain));
    std::vector<std::unique_ptr<AnyTopic>> topics;
    std::vector<std::unique_ptr<AnyReader>> readers;
    std::vector<std::uint16_t> channels;
    dds::WaitSet ws(p);
    for (const dds::TopicInfo& info : dds::topics()) {
      topics.push_back(std::make_unique<AnyTopic>(p, info));
      readers.push_back(std::make_unique<AnyReader>(p, *topics.back()));
      ws.add(readers.back()->get());
      if (!mcap) continue;
      std::uint16_t schema;
      if (!info.ros2_type.empty()) {
        schema = bag->add_schema(std::string(info.ros2_type), "ros2msg", dds::ros2_msg_definition(info.ros2_type));
        channels.push_back(bag->add_channel(schema, mcap_topic(info.name), "cdr", {{"offered_qos_profiles", offered_qos(info)}}));
      } else {
        // "autodrone::msg::World" -> "autodrone/msg/World"
        std::string name = info.descriptor->m_typename;
        for (std::size_t k; (k = name.find("::")) != std::string::npos;) name.replace(k, 2, "/");
        schema = bag->add_schema(name, "jsonschema", info.json_schema().dump());
        channels.push_back(bag->add_channel(schema, mcap_topic(info.name), "json", {{"offered_qos_profiles", offered_qos(info)}}));
      }
    }
    if (!mcap) out << nlohmann::json{{"autodrone_recording", 1}, {"domain", domain}}.dump() << "\n";
    const auto t0 = std::chrono::steady_clock::now();
    long recorded = 0;
    for (;;) {
      const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (stop_requested() || (duration > 0 && now >= duration)) break;
      ws.wait(50ms);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (std::size_t k = 0; k < readers.size(); ++k) {
        AnyReader& r = *readers[k];
        if (!mcap) {
          recorded += r.take([&](const nlohmann::json& j, const dds_sample_info_t&) {
            out << nlohmann::json{{"t", t}, {"topic", r.info().name}, {"sample", j}}.dump() << "\n";
          });
        } else if (!r.info().ros2_type.empty()) {
          recorded += r.take_serialized([&](const std::string& cdr, const dds_sample_info_t& si) {
            bag->write(channels[k], now_ns(), static_cast<std::uint64_t>(si.source_timestamp), cdr);
          });
        } else {
          recorded += r.take([&](const nlohmann::json& j, const dds_sample_info_t& si) {
            bag->write(channels[k], now_ns(), static_cast<std::uint64_t>(si.source_timestamp), j.dump());
          });
        }
      }
    }
    if (mcap) {
      bag->close();
    } else {
      out.flush();
      if (!out) {
        std::fprintf(stderr, "autodrone-record: %s: write failed\n", file.c_str());
        return kFailed;
      }
    }
    std::fprintf(stderr, "autodrone-record: %ld samples in %s (%s)\n", recorded, file.c_str(), format.c_str());
    return recorded > 0 ? kOk : kFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autodrone-record: %s\n", e.what());
    return kFailed;
  }
}
