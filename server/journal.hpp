#pragma once
// The order journal: every request a client made (orders and commands, in
// the order they were applied, with the step they were applied before) and
// marks of how far the run got, as JSON lines. A crashed server is resumed by
// replaying the scenario with these requests at their steps (resume.hpp): the
// simulation is deterministic, so the replay reaches the state it had.
//
// Line 1 is the header; then one record a line:
//   {"autodrone_journal":1,"scenario":"/abs/city.yaml","scenario_crc":..., "seed":11}
//   {"step":120,"client":"c1","request":4,"order":{"id":"o1","to":[10,20,0],"payload":0.5,"release":0,"priority":0}}
//   {"step":300,"client":"c1","request":5,"command":"speed","value":20,"steps":0}
//   {"step":900,"mark":18.0,"events":57,"hash":1234}
//   {"step":900,"resumed":18.0}
// A record is whole when its line ends in a newline and parses.
#include "requests.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace autodrone::server {

/// A journal that cannot be written or read: names the file and says why.
class JournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JournalHeader {
  std::string scenario;             ///< the scenario file, absolute
  std::uint32_t scenario_crc = 0;   ///< CRC-32 of its text: a changed file cannot be resumed
  std::uint64_t seed = 0;           ///< the seed the run used (after --seed)
};

struct JournalRecord {
  enum class Kind { request, mark, resumed };
  Kind kind = Kind::request;
  std::uint64_t step = 0;       ///< the world's steps taken when it was applied (requests) or reached (marks)
  Request request;              ///< request: as decoded from the client's sample
  double sim_time = 0;          ///< mark, resumed: s
  std::uint64_t events = 0;     ///< mark: events emitted so far
  std::uint64_t hash = 0;       ///< mark: World::state_hash() then (0: not taken)
};

/// When a request's record reaches the disk.
enum class JournalSync {
  always,  ///< fdatasync after each request's record, before its reply goes out (survives a power loss)
  none,    ///< written (survives the server's crash, not the machine's)
};

/// CRC-32 (zlib) of a file's bytes; throws JournalError when it cannot be read.
std::uint32_t file_crc(const std::filesystem::path& file);

/// Appends records. Marks are written but never synced: they are no promise
/// to a client. Every write is checked: a short write or failed sync throws
/// JournalError naming the file and the system's reason (a full disk, say).
class JournalWriter {
 public:
  /// Creates `file` anew with `header` (truncating an old one).
  JournalWriter(const std::filesystem::path& file, const JournalHeader& header, JournalSync sync);
  /// Continues an existing journal after its first `whole_bytes` (a cut last record is cut off).
  JournalWriter(const std::filesystem::path& file, std::uint64_t whole_bytes, JournalSync sync);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// A request about to be applied before step `step` (synced per the policy).
  void request(std::uint64_t step, const Request& r);
  /// How far the run got: `events` emitted so far, the state hash (0 for none).
  void mark(std::uint64_t step, double sim_time, std::uint64_t events, std::uint64_t hash);
  /// That the run was resumed here.
  void resumed(std::uint64_t step, double sim_time);
  const std::filesystem::path& file() const { return file_; }
  /// Records written and fdatasync calls made, for the report.
  std::uint64_t records() const { return records_; }
  std::uint64_t syncs() const { return syncs_; }

 private:
  void write_line(const std::string& line, bool sync);
  std::filesystem::path file_;
  int fd_ = -1;
  JournalSync sync_;
  std::uint64_t records_ = 0, syncs_ = 0;
};

struct Journal {
  JournalHeader header;
  std::vector<JournalRecord> records;
  std::uint64_t whole_bytes = 0;  ///< bytes up to the end of the last whole record
  std::string cut;                ///< empty, or what was left off: "line 57 is cut (31 bytes after byte 4096)"
};

/// Reads a journal. A last line that is cut (no newline, or not JSON: a crash
/// mid-write) is left off and named in `cut`; any other bad line throws
/// JournalError with its file and line.
Journal read_journal(const std::filesystem::path& file);

/// A request's JSON as journaled (NaN and infinities as null), and back.
std::string request_json(const Request& r);
Request request_from_json(const std::string& text);

}  // namespace autodrone::server
