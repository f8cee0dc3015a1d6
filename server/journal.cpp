#include "journal.hpp"

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace autodrone::server {
namespace {

using nlohmann::json;

// Doubles exactly (nlohmann writes the shortest text that reads back the
// same); NaN and infinities as text, since JSON has no such numbers.
json number(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
}
double number(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::nan("");
  if (s == "inf") return INFINITY;
  if (s == "-inf") return -INFINITY;
  throw std::runtime_error("not a number: " + s);
}

std::string system_error(const std::filesystem::path& file, const char* what) {
  return file.string() + ": cannot " + what + ": " + std::strerror(errno);
}

}  // namespace

std::uint32_t file_crc(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw JournalError(file.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  return static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size())));
}

namespace {
json request_object(const Request& r) {
  json j{{"client", r.client_id}, {"request", r.request_id}};
  if (r.is_order) {
    const sim::OrderDef& o = r.order;
    json order{{"id", o.id},
               {"to", {number(o.destination.x()), number(o.destination.y()), number(o.altitude)}},
               {"payload", number(o.payload)},
               {"release", number(o.release)},
               {"priority", o.priority}};
    if (o.deadline) order["deadline"] = number(*o.deadline);
    j["order"] = order;
  } else {
    j["command"] = r.command;
    j["steps"] = r.steps;
    j["value"] = number(r.value);
    if (!r.polygon.points.empty()) {
      json pts = json::array();
      for (const auto& p : r.polygon.points) pts.push_back({number(p.x()), number(p.y())});
      j["polygon"] = {{"points", pts}, {"height", number(r.polygon.height_m)}};
    }
  }
  return j;
}
}  // namespace

std::string request_json(const Request& r) { return request_object(r).dump(); }

namespace {
Request request_from(const json& j) {
  Request r;
  r.client_id = j.at("client").get<std::string>();
  r.request_id = j.at("request").get<std::uint64_t>();
  if (j.contains("order")) {
    const json& o = j.at("order");
    r.is_order = true;
    r.order.id = o.at("id").get<std::string>();
    const json& to = o.at("to");
    r.order.destination = {number(to.at(0)), number(to.at(1))};
    r.order.altitude = number(to.at(2));
    r.order.payload = number(o.at("payload"));
    r.order.release = number(o.at("release"));
    r.order.priority = o.at("priority").get<int>();
    if (o.contains("deadline")) r.order.deadline = number(o.at("deadline"));
  } else {
    r.command = j.at("command").get<std::string>();
    r.steps = j.at("steps").get<std::int64_t>();
    r.value = number(j.at("value"));
    if (j.contains("polygon")) {
      for (const json& p : j.at("polygon").at("points")) r.polygon.points.emplace_back(number(p.at(0)), number(p.at(1)));
      r.polygon.height_m = number(j.at("polygon").at("height"));
    }
  }
  return r;
}
}  // namespace

Request request_from_json(const std::string& text) { return request_from(json::parse(text)); }

JournalWriter::JournalWriter(const std::filesystem::path& file, const JournalHeader& header, JournalSync sync) : file_(file), sync_(sync) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw JournalError(system_error(file, "write"));
  write_line(json{{"autodrone_journal", 1}, {"scenario", header.scenario}, {"scenario_crc", header.scenario_crc}, {"seed", header.seed}}.dump(), true);
}

JournalWriter::JournalWriter(const std::filesystem::path& file, std::uint64_t whole_bytes, JournalSync sync) : file_(file), sync_(sync) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) throw JournalError(system_error(file, "write"));
  // A record cut by the crash is cut off, so that the next one starts on its own line.
  if (::ftruncate(fd_, static_cast<off_t>(whole_bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0) {
    const std::string why = system_error(file, "write");
    ::close(fd_);
    throw JournalError(why);
  }
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::write_line(const std::string& text, bool sync) {
  const std::string line = text + "\n";
  const off_t start = ::lseek(fd_, 0, SEEK_CUR);
  for (std::size_t done = 0; done < line.size();) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // A full disk can take part of a record: cut it off again, so that the
      // journal stays whole records and a later write starts on a fresh line.
      const std::string why = system_error(file_, "write");
      if (start >= 0 && ::ftruncate(fd_, start) == 0) (void)::lseek(fd_, start, SEEK_SET);
      throw JournalError(why);
    }
    done += static_cast<std::size_t>(n);
  }
  ++records_;
  if (sync && sync_ == JournalSync::always) {
    if (::fdatasync(fd_) != 0) throw JournalError(system_error(file_, "sync"));
    ++syncs_;
  }
}

void JournalWriter::request(std::uint64_t step, const Request& r) {
  json j = request_object(r);
  j["step"] = step;
  write_line(j.dump(), true);
}

void JournalWriter::mark(std::uint64_t step, double sim_time, std::uint64_t events, std::uint64_t hash) {
  write_line(json{{"step", step}, {"mark", sim_time}, {"events", events}, {"hash", hash}}.dump(), false);
}

void JournalWriter::resumed(std::uint64_t step, double sim_time) { write_line(json{{"step", step}, {"resumed", sim_time}}.dump(), true); }

Journal read_journal(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw JournalError(file.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  Journal j;
  std::size_t at = 0;
  for (int line = 1; at < text.size(); ++line) {
    const std::size_t nl = text.find('\n', at);
    const std::string body = text.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    const json record = json::parse(body, nullptr, false);
    const bool last = nl == std::string::npos || nl + 1 == text.size();
    if (nl == std::string::npos || record.is_discarded() || !record.is_object()) {
      if (!last) throw JournalError(file.string() + ":" + std::to_string(line) + ": not a journal record (the journal is damaged, not only cut)");
      j.cut = "line " + std::to_string(line) + " is cut (" + std::to_string(text.size() - at) + " bytes after byte " + std::to_string(at) +
              "): read up to the last whole record";
      break;
    }
    try {
      if (line == 1) {
        if (record.value("autodrone_journal", 0) != 1) throw std::runtime_error("not an AutoDrone journal (no autodrone_journal: 1 header)");
        j.header.scenario = record.at("scenario").get<std::string>();
        j.header.scenario_crc = record.at("scenario_crc").get<std::uint32_t>();
        j.header.seed = record.at("seed").get<std::uint64_t>();
      } else {
        JournalRecord r;
        r.step = record.at("step").get<std::uint64_t>();
        if (record.contains("mark")) {
          r.kind = JournalRecord::Kind::mark;
          r.sim_time = record.at("mark").get<double>();
          r.events = record.at("events").get<std::uint64_t>();
          r.hash = record.at("hash").get<std::uint64_t>();
        } else if (record.contains("resumed")) {
          r.kind = JournalRecord::Kind::resumed;
          r.sim_time = record.at("resumed").get<double>();
        } else {
          r.request = request_from(record);
        }
        if (!j.records.empty() && r.step < j.records.back().step) throw std::runtime_error("its step goes back in time");
        j.records.push_back(std::move(r));
      }
    } catch (const std::exception& e) {
      throw JournalError(file.string() + ":" + std::to_string(line) + ": " + e.what());
    }
    j.whole_bytes = nl + 1;
    at = nl + 1;
  }
  if (j.whole_bytes == 0) throw JournalError(file.string() + ": no journal header (empty, or cut before its first line ended)");
  return j;
}

}  // namespace autodrone::server
