#pragma once
// MCAP, the container of rosbag2 and Foxglove, written and read from its
// public specification (https://mcap.dev/spec, format version 0): magic,
// Header, a data section of Schema, Channel and Chunk records (each chunk
// followed by its Message Index records), Data End with the data section's
// CRC, a summary section (Schemas, Channels, Statistics, Chunk Indexes) with
// its Summary Offsets, and the Footer with the summary's CRC. Chunks are
// written uncompressed (compression ""); CRCs are zlib's CRC-32.
// No DDS here: autodrone-render reads recordings without it.
#include <cstdint>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace autodrone::mcap {

/// Thrown for a file that is not MCAP or is damaged; what() names the file,
/// the byte offset and what is wrong.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name;      ///< e.g. "nav_msgs/msg/OccupancyGrid"
  std::string encoding;  ///< "ros2msg", "jsonschema", ...
  std::string data;      ///< the schema text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;             ///< e.g. "/map"
  std::string message_encoding;  ///< "cdr", "json", ...
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< ns since the epoch
  std::uint64_t publish_time = 0;  ///< ns since the epoch
  std::string data;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// The file's index, from its summary section.
struct ChunkIndex {
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::uint64_t chunk_start_offset = 0, chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};

/// Writes an MCAP file. Records go to the file as they are made; messages are
/// gathered in chunks of about `chunk_bytes` and indexed. close() (or the
/// destructor) writes the summary and the footer.
class Writer {
 public:
  /// Opens `path` for writing; throws Error if it cannot.
  Writer(const std::string& path, const std::string& profile, const std::string& library, std::size_t chunk_bytes = 1 << 20);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Adds a schema; returns its id (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Adds a channel on a schema (0: none); returns its id (0, 1, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// Adds a message on a channel made by add_channel. Times in ns since the epoch.
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, std::string_view data);
  /// Ends the file; throws Error if the disk refuses it. Idempotent.
  void close();
  /// Messages written so far.
  std::uint64_t messages() const { return stats_.message_count; }

 private:
  void put_record(std::uint8_t opcode, const std::string& content, std::string* to = nullptr);
  void flush_chunk();
  std::string path_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::size_t chunk_bytes_;
  std::string chunk_;  // the open chunk's records
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel -> (time, offset)
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  Statistics stats_;
  bool closed_ = false;
};

/// Reads an MCAP file whole: checks the magic at both ends, the data
/// section's CRC, every chunk's CRC and the summary's CRC, and that the
/// summary's index agrees with the chunks. Throws Error on anything else.
class Reader {
 public:
  explicit Reader(const std::string& path);
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const Statistics& statistics() const { return stats_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  /// Every message in file order.
  const std::vector<Message>& messages() const { return messages_; }
  /// The channel of a message; throws Error for an unknown id.
  const Channel& channel(std::uint16_t id) const;

 private:
  std::string path_, profile_, library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<Message> messages_;
};

/// True if the file starts with MCAP's magic (a cheap test of the format).
bool looks_like_mcap(const std::string& path);

}  // namespace autodrone::mcap
