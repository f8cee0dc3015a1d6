#include "autodrone/mcap/mcap.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <iterator>
#include <tuple>

namespace autodrone::mcap {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06, kMessageIndex = 0x07,
  kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

std::uint32_t crc(std::uint32_t running, const char* data, std::size_t n) {
  // zlib takes uInt lengths: feed it in pieces below 4 GiB.
  while (n > 0) {
    const uInt piece = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    running = static_cast<std::uint32_t>(crc32(running, reinterpret_cast<const Bytef*>(data), piece));
    data += piece, n -= piece;
  }
  return running;
}

// Little-endian builders.
template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}
void put_string(std::string& s, std::string_view v) {
  put<std::uint32_t>(s, static_cast<std::uint32_t>(v.size()));
  s.append(v);
}
void put_map(std::string& s, const std::map<std::string, std::string>& m) {
  std::string body;
  for (const auto& [k, v] : m) put_string(body, k), put_string(body, v);
  put_string(s, body);
}
template <class V>
void put_u16_u64_map(std::string& s, const std::map<std::uint16_t, V>& m) {
  std::string body;
  for (const auto& [k, v] : m) put<std::uint16_t>(body, k), put<std::uint64_t>(body, static_cast<std::uint64_t>(v));
  put_string(s, body);
}

// A bounded reader over a byte range that names the file and offset when it runs out.
struct Cursor {
  const std::string& file;
  const char* base;  // start of the file, for offsets in messages
  const char* at;
  const char* end;
  [[noreturn]] void fail(const std::string& why) const {
    throw Error(file + ": at byte " + std::to_string(at - base) + ": " + why);
  }
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end - at) < n) fail("truncated (needs " + std::to_string(n) + " more bytes)");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::string bytes(std::size_t n) {
    need(n);
    std::string s(at, n);
    at += n;
    return s;
  }
  std::string string() { return bytes(get<std::uint32_t>()); }
  std::map<std::string, std::string> map() {
    const std::uint32_t n = get<std::uint32_t>();
    need(n);
    Cursor in{file, base, at, at + n};
    std::map<std::string, std::string> m;
    while (in.at < in.end) {
      std::string k = in.string();
      m[k] = in.string();
    }
    at += n;
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> u16_u64_map() {
    const std::uint32_t n = get<std::uint32_t>();
    need(n);
    Cursor in{file, base, at, at + n};
    std::map<std::uint16_t, std::uint64_t> m;
    while (in.at < in.end) {
      const auto k = in.get<std::uint16_t>();
      m[k] = in.get<std::uint64_t>();
    }
    at += n;
    return m;
  }
};

Schema read_schema(Cursor& c) {
  Schema s;
  s.id = c.get<std::uint16_t>();
  s.name = c.string();
  s.encoding = c.string();
  s.data = c.string();
  return s;
}
Channel read_channel(Cursor& c) {
  Channel ch;
  ch.id = c.get<std::uint16_t>();
  ch.schema_id = c.get<std::uint16_t>();
  ch.topic = c.string();
  ch.message_encoding = c.string();
  ch.metadata = c.map();
  return ch;
}
Message read_message(Cursor& c) {
  Message m;
  m.channel_id = c.get<std::uint16_t>();
  m.sequence = c.get<std::uint32_t>();
  m.log_time = c.get<std::uint64_t>();
  m.publish_time = c.get<std::uint64_t>();
  m.data.assign(c.at, c.end);
  return m;
}
std::string schema_content(const Schema& s) {
  std::string c;
  put<std::uint16_t>(c, s.id);
  put_string(c, s.name);
  put_string(c, s.encoding);
  put_string(c, s.data);
  return c;
}
std::string channel_content(const Channel& ch) {
  std::string c;
  put<std::uint16_t>(c, ch.id);
  put<std::uint16_t>(c, ch.schema_id);
  put_string(c, ch.topic);
  put_string(c, ch.message_encoding);
  put_map(c, ch.metadata);
  return c;
}

}  // namespace

Writer::Writer(const std::string& path, const std::string& profile, const std::string& library, std::size_t chunk_bytes)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc), chunk_bytes_(std::max<std::size_t>(chunk_bytes, 1024)) {
  if (!out_) throw Error(path + ": cannot write");
  out_.write(kMagic, sizeof kMagic);
  data_crc_ = crc(0, kMagic, sizeof kMagic);
  offset_ = sizeof kMagic;
  std::string h;
  put_string(h, profile);
  put_string(h, library);
  put_record(kHeader, h);
}

Writer::~Writer() {
  try {
    close();
  } catch (const Error&) {
    // A destructor cannot report it: close() explicitly to see the error.
  }
}

void Writer::put_record(std::uint8_t opcode, const std::string& content, std::string* to) {
  std::string r;
  r.reserve(9 + content.size());
  put<std::uint8_t>(r, opcode);
  put<std::uint64_t>(r, content.size());
  r += content;
  if (to) {
    *to += r;
    return;
  }
  out_.write(r.data(), static_cast<std::streamsize>(r.size()));
  data_crc_ = crc(data_crc_, r.data(), r.size());
  offset_ += r.size();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  put_record(kSchema, schema_content(s));
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) throw Error(path_ + ": channel " + topic + " names schema " + std::to_string(schema_id) + ", not added");
  Channel ch{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  put_record(kChannel, channel_content(ch));
  channels_.push_back(std::move(ch));
  return channels_.back().id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, std::string_view data) {
  if (closed_) throw Error(path_ + ": write after close");
  if (channel_id >= channels_.size()) throw Error(path_ + ": no channel " + std::to_string(channel_id));
  std::string m;
  m.reserve(22 + data.size());
  put<std::uint16_t>(m, channel_id);
  put<std::uint32_t>(m, sequence_[channel_id]++);
  put<std::uint64_t>(m, log_time);
  put<std::uint64_t>(m, publish_time);
  m.append(data);
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time), chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  put_record(kMessage, m, &chunk_);
  if (stats_.message_count == 0) stats_.message_start_time = stats_.message_end_time = log_time;
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ix;
  ix.message_start_time = chunk_start_, ix.message_end_time = chunk_end_;
  ix.chunk_start_offset = offset_;
  ix.compression = "";
  ix.compressed_size = ix.uncompressed_size = chunk_.size();
  std::string c;
  put<std::uint64_t>(c, chunk_start_);
  put<std::uint64_t>(c, chunk_end_);
  put<std::uint64_t>(c, chunk_.size());
  put<std::uint32_t>(c, crc(0, chunk_.data(), chunk_.size()));
  put_string(c, "");
  put<std::uint64_t>(c, chunk_.size());
  c += chunk_;
  put_record(kChunk, c);
  ix.chunk_length = offset_ - ix.chunk_start_offset;
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    ix.message_index_offsets[channel] = offset_;
    std::string mi, body;
    put<std::uint16_t>(mi, channel);
    for (const auto& [t, off] : entries) put<std::uint64_t>(body, t), put<std::uint64_t>(body, off);
    put_string(mi, body);
    put_record(kMessageIndex, mi);
  }
  ix.message_index_length = offset_ - index_start;
  chunks_.push_back(std::move(ix));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  if (!out_) throw Error(path_ + ": write failed (is the disk full?)");
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  std::string de;
  put<std::uint32_t>(de, data_crc_);
  put_record(kDataEnd, de);
  // The summary: its bytes and the footer's first fields are under the summary CRC.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto emit = [&](std::uint8_t op, const std::string& content) {
    std::string r;
    put_record(op, content, &r);
    out_.write(r.data(), static_cast<std::streamsize>(r.size()));
    summary_crc = crc(summary_crc, r.data(), r.size());
    offset_ += r.size();
  };
  auto group = [&](std::uint8_t op, const std::vector<std::string>& contents) {
    if (contents.empty()) return;
    const std::uint64_t start = offset_;
    for (const std::string& c : contents) emit(op, c);
    groups.emplace_back(op, start, offset_ - start);
  };
  std::vector<std::string> s, ch, ci;
  for (const Schema& x : schemas_) s.push_back(schema_content(x));
  for (const Channel& x : channels_) ch.push_back(channel_content(x));
  for (const ChunkIndex& x : chunks_) {
    std::string c;
    put<std::uint64_t>(c, x.message_start_time);
    put<std::uint64_t>(c, x.message_end_time);
    put<std::uint64_t>(c, x.chunk_start_offset);
    put<std::uint64_t>(c, x.chunk_length);
    put_u16_u64_map(c, x.message_index_offsets);
    put<std::uint64_t>(c, x.message_index_length);
    put_string(c, x.compression);
    put<std::uint64_t>(c, x.compressed_size);
    put<std::uint64_t>(c, x.uncompressed_size);
    ci.push_back(std::move(c));
  }
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  std::string st;
  put<std::uint64_t>(st, stats_.message_count);
  put<std::uint16_t>(st, stats_.schema_count);
  put<std::uint32_t>(st, stats_.channel_count);
  put<std::uint32_t>(st, stats_.attachment_count);
  put<std::uint32_t>(st, stats_.metadata_count);
  put<std::uint32_t>(st, stats_.chunk_count);
  put<std::uint64_t>(st, stats_.message_start_time);
  put<std::uint64_t>(st, stats_.message_end_time);
  put_u16_u64_map(st, stats_.channel_message_counts);
  group(kSchema, s);
  group(kChannel, ch);
  group(kStatistics, {st});
  group(kChunkIndex, ci);
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, start, length] : groups) {
    std::string c;
    put<std::uint8_t>(c, op);
    put<std::uint64_t>(c, start);
    put<std::uint64_t>(c, length);
    emit(kSummaryOffset, c);
  }
  std::string footer;
  put<std::uint8_t>(footer, kFooter);
  put<std::uint64_t>(footer, 20);
  put<std::uint64_t>(footer, summary_start);
  put<std::uint64_t>(footer, summary_offset_start);
  summary_crc = crc(summary_crc, footer.data(), footer.size());
  put<std::uint32_t>(footer, summary_crc);
  footer.append(kMagic, sizeof kMagic);
  out_.write(footer.data(), static_cast<std::streamsize>(footer.size()));
  offset_ += footer.size();
  out_.flush();
  if (!out_) throw Error(path_ + ": write failed (is the disk full?)");
  out_.close();
}

bool looks_like_mcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, sizeof head);
  return in.gcount() == sizeof head && std::memcmp(head, kMagic, sizeof kMagic) == 0;
}

Reader::Reader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read");
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const char* base = file.data();
  Cursor c{path, base, base, base + file.size()};
  if (file.size() < 2 * sizeof kMagic || std::memcmp(base, kMagic, sizeof kMagic) != 0) c.fail("not an MCAP file (no magic at its start)");
  if (std::memcmp(base + file.size() - sizeof kMagic, kMagic, sizeof kMagic) != 0) {
    c.at = base + file.size() - sizeof kMagic;
    c.fail("no magic at its end: the file was cut short (a recorder stopped before closing it?)");
  }
  c.at += sizeof kMagic;
  c.end -= sizeof kMagic;
  bool data_end = false, footer = false, have_stats = false;
  // Schemas, channels and messages read the same inside a chunk and outside one.
  auto take = [&](std::uint8_t op, Cursor& r) {
    if (op == kSchema) {
      Schema x = read_schema(r);
      schemas_[x.id] = std::move(x);
    } else if (op == kChannel) {
      Channel x = read_channel(r);
      channels_[x.id] = std::move(x);
    } else if (op == kMessage) {
      Message m = read_message(r);
      if (!channels_.count(m.channel_id)) r.fail("a message on channel " + std::to_string(m.channel_id) + ", which no Channel record defines");
      messages_.push_back(std::move(m));
    }
  };
  std::uint64_t chunks_seen = 0;
  std::map<std::uint64_t, std::uint64_t> chunk_lengths;  // offset -> record length
  while (c.at < c.end && !footer) {
    const char* record = c.at;
    const auto op = c.get<std::uint8_t>();
    const auto len = c.get<std::uint64_t>();
    c.need(len);
    Cursor r{path, base, c.at, c.at + len};
    c.at += len;
    switch (op) {
      case kHeader:
        profile_ = r.string();
        library_ = r.string();
        break;
      case kSchema:
      case kChannel:
      case kMessage:
        take(op, r);
        break;
      case kChunk: {
        chunk_lengths[static_cast<std::uint64_t>(record - base)] = static_cast<std::uint64_t>(c.at - record);
        ++chunks_seen;
        r.get<std::uint64_t>(), r.get<std::uint64_t>();
        const auto uncompressed_size = r.get<std::uint64_t>();
        const auto uncompressed_crc = r.get<std::uint32_t>();
        const std::string compression = r.string();
        const auto size = r.get<std::uint64_t>();
        r.need(size);
        if (!compression.empty()) r.fail("a chunk compressed with \"" + compression + "\": this reader takes uncompressed chunks only");
        if (size != uncompressed_size) r.fail("an uncompressed chunk whose sizes differ");
        if (uncompressed_crc != 0 && crc(0, r.at, size) != uncompressed_crc) r.fail("the chunk's CRC does not match its records");
        Cursor records{path, base, r.at, r.at + size};
        while (records.at < records.end) {
          const auto iop = records.get<std::uint8_t>();
          const auto ilen = records.get<std::uint64_t>();
          records.need(ilen);
          Cursor ir{path, base, records.at, records.at + ilen};
          records.at += ilen;
          take(iop, ir);
        }
        break;
      }
      case kDataEnd: {
        const auto want = r.get<std::uint32_t>();
        if (want != 0 && crc(0, base, static_cast<std::size_t>(record - base)) != want) r.fail("the data section's CRC does not match");
        data_end = true;
        break;
      }
      case kStatistics: {
        stats_.message_count = r.get<std::uint64_t>();
        stats_.schema_count = r.get<std::uint16_t>();
        stats_.channel_count = r.get<std::uint32_t>();
        stats_.attachment_count = r.get<std::uint32_t>();
        stats_.metadata_count = r.get<std::uint32_t>();
        stats_.chunk_count = r.get<std::uint32_t>();
        stats_.message_start_time = r.get<std::uint64_t>();
        stats_.message_end_time = r.get<std::uint64_t>();
        stats_.channel_message_counts = r.u16_u64_map();
        have_stats = true;
        break;
      }
      case kChunkIndex: {
        ChunkIndex x;
        x.message_start_time = r.get<std::uint64_t>();
        x.message_end_time = r.get<std::uint64_t>();
        x.chunk_start_offset = r.get<std::uint64_t>();
        x.chunk_length = r.get<std::uint64_t>();
        x.message_index_offsets = r.u16_u64_map();
        x.message_index_length = r.get<std::uint64_t>();
        x.compression = r.string();
        x.compressed_size = r.get<std::uint64_t>();
        x.uncompressed_size = r.get<std::uint64_t>();
        chunk_indexes_.push_back(std::move(x));
        break;
      }
      case kFooter: {
        const auto summary_start = r.get<std::uint64_t>();
        r.get<std::uint64_t>();
        const auto want = r.get<std::uint32_t>();
        if (summary_start > static_cast<std::uint64_t>(record - base)) r.fail("the footer's summary offset lies past the footer");
        if (summary_start != 0 && want != 0 &&
            crc(0, base + summary_start, static_cast<std::size_t>(record - base) + 1 + 8 + 16 - summary_start) != want)
          r.fail("the summary's CRC does not match");
        footer = true;
        break;
      }
      default:
        break;  // message indexes, summary offsets and records this reader does not use
    }
  }
  if (!footer) c.fail("no Footer record");
  if (!data_end) c.fail("no Data End record");
  // The index must agree with the chunks it points to.
  for (const ChunkIndex& x : chunk_indexes_) {
    const auto it = chunk_lengths.find(x.chunk_start_offset);
    if (it == chunk_lengths.end() || it->second != x.chunk_length)
      throw Error(path + ": the summary indexes a chunk at byte " + std::to_string(x.chunk_start_offset) + " that is not there");
  }
  if (have_stats && (stats_.message_count != messages_.size() || stats_.chunk_count != chunks_seen))
    throw Error(path + ": the statistics count " + std::to_string(stats_.message_count) + " messages in " + std::to_string(stats_.chunk_count) +
                " chunks; the file holds " + std::to_string(messages_.size()) + " in " + std::to_string(chunks_seen));
}

const Channel& Reader::channel(std::uint16_t id) const {
  const auto it = channels_.find(id);
  if (it == channels_.end()) throw Error(path_ + ": no channel " + std::to_string(id));
  return it->second;
}

}  // namespace autodrone::mcap
