#include "autodrone/mcap/mcap.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace mc = autodrone::mcap;

namespace {

std::string temp(const std::string& name) { return (std::filesystem::temp_directory_path() / ("autodrone_mcap_" + name)).string(); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void spit(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// Two channels, 500 messages, small chunks so there are several.
std::string write_sample(const std::string& name) {
  const std::string path = temp(name);
  mc::Writer w(path, "ros2", "test", 4096);
  const auto s = w.add_schema("rosgraph_msgs/msg/Clock", "ros2msg", "builtin_interfaces/Time clock\n");
  const auto a = w.add_channel(s, "/clock", "cdr", {{"offered_qos_profiles", "- history: 1"}});
  const auto b = w.add_channel(0, "/notes", "json");
  for (std::uint64_t k = 0; k < 500; ++k) w.write(k % 5 ? a : b, 1000 + k, 900 + k, "message " + std::to_string(k));
  EXPECT_EQ(w.messages(), 500u);
  w.close();
  return path;
}

std::string expect_refused(const std::string& path) {
  try {
    mc::Reader r(path);
  } catch (const mc::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

}  // namespace

TEST(Mcap, WhatIsWrittenReadsBackWithItsSummaryAndIndex) {
  const std::string path = write_sample("roundtrip.mcap");
  ASSERT_TRUE(mc::looks_like_mcap(path));
  const mc::Reader r(path);
  EXPECT_EQ(r.profile(), "ros2");
  EXPECT_EQ(r.library(), "test");
  ASSERT_EQ(r.schemas().size(), 1u);
  EXPECT_EQ(r.schemas().at(1).name, "rosgraph_msgs/msg/Clock");
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channel(0).topic, "/clock");
  EXPECT_EQ(r.channel(0).metadata.at("offered_qos_profiles"), "- history: 1");
  EXPECT_EQ(r.channel(1).schema_id, 0);
  ASSERT_EQ(r.messages().size(), 500u);
  EXPECT_EQ(r.messages()[7].data, "message 7");
  EXPECT_EQ(r.messages()[7].log_time, 1007u);
  EXPECT_EQ(r.messages()[7].publish_time, 907u);
  EXPECT_EQ(r.messages()[6].sequence, 4u);  // the 5th message on /clock (0, 5 went to /notes)
  const mc::Statistics& st = r.statistics();
  EXPECT_EQ(st.message_count, 500u);
  EXPECT_EQ(st.channel_message_counts.at(0), 400u);
  EXPECT_EQ(st.channel_message_counts.at(1), 100u);
  EXPECT_EQ(st.message_start_time, 1000u);
  EXPECT_EQ(st.message_end_time, 1499u);
  EXPECT_GT(st.chunk_count, 2u);
  ASSERT_EQ(r.chunk_indexes().size(), st.chunk_count);
  // Each chunk index points at a chunk (opcode 0x06) and at its message indexes (0x07).
  const std::string bytes = slurp(path);
  for (const mc::ChunkIndex& x : r.chunk_indexes()) {
    EXPECT_EQ(bytes[x.chunk_start_offset], '\x06');
    for (const auto& [channel, offset] : x.message_index_offsets) EXPECT_EQ(bytes[offset], '\x07');
    EXPECT_EQ(x.compression, "");
  }
}

TEST(Mcap, AChangedByteIsCaughtByACrc) {
  const std::string path = write_sample("crc.mcap");
  std::string bytes = slurp(path);
  const std::size_t at = bytes.find("message 250");
  ASSERT_NE(at, std::string::npos);
  bytes[at] = 'M';  // inside a chunk
  spit(temp("crc-chunk.mcap"), bytes);
  EXPECT_NE(expect_refused(temp("crc-chunk.mcap")).find("CRC does not match"), std::string::npos);
  bytes = slurp(path);
  const std::size_t topic = bytes.rfind("/notes");  // its copy in the summary
  bytes[topic + 1] = 'N';
  spit(temp("crc-summary.mcap"), bytes);
  EXPECT_NE(expect_refused(temp("crc-summary.mcap")).find("the summary's CRC does not match"), std::string::npos);
}

TEST(Mcap, ACutOrForeignFileIsRefusedWithItsOffset) {
  const std::string bytes = slurp(write_sample("cut.mcap"));
  spit(temp("cut-short.mcap"), bytes.substr(0, bytes.size() / 2));
  const std::string why = expect_refused(temp("cut-short.mcap"));
  EXPECT_NE(why.find("cut-short.mcap: at byte " + std::to_string(bytes.size() / 2 - 8) + ": no magic at its end"), std::string::npos) << why;
  spit(temp("foreign.mcap"), "{\"autodrone_recording\":1}\n");
  EXPECT_FALSE(mc::looks_like_mcap(temp("foreign.mcap")));
  EXPECT_NE(expect_refused(temp("foreign.mcap")).find("not an MCAP file"), std::string::npos);
  EXPECT_NE(expect_refused(temp("missing.mcap")).find("cannot read"), std::string::npos);
  EXPECT_THROW(mc::Writer("/nonexistent-dir/x.mcap", "ros2", "test"), mc::Error);
}

TEST(Mcap, AnEmptyRecordingIsStillAWholeFile) {
  const std::string path = temp("empty.mcap");
  {
    mc::Writer w(path, "ros2", "test");
  }  // the destructor closes it
  const mc::Reader r(path);
  EXPECT_TRUE(r.messages().empty());
  EXPECT_EQ(r.statistics().message_count, 0u);
  EXPECT_THROW(r.channel(0), mc::Error);
}
