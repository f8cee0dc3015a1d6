#include "autodrone/sweep/plan.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace autodrone::sweep {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Written to a temporary name and renamed: a reader sees the old file or the whole new one.
void write_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!(out << text) || !out.flush()) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot write: " + ec.message());
}

}  // namespace

RunFiles run_files(const std::filesystem::path& dir, const std::string& name) {
  const std::filesystem::path r = dir / "runs" / name;
  return {r.string() + ".yaml", r.string() + ".report.json", r.string() + ".events.jsonl", r.string() + ".log", r.string() + ".exit"};
}

void write_plan(const std::filesystem::path& dir, const Plan& plan) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "runs", ec);
  if (ec) throw std::runtime_error((dir / "runs").string() + ": cannot make the folder: " + ec.message());
  nlohmann::json runs = nlohmann::json::array();
  for (const RunDef& r : plan.runs) {
    runs.push_back({{"name", r.name}, {"values", r.values}, {"seed", r.seed}});
    const RunFiles f = run_files(dir, r.name);
    if (read_text(f.scenario) == r.scenario) continue;
    // A changed scenario: its old outputs belong to another run.
    for (const auto& old : {f.report, f.events, f.log, f.exit}) std::filesystem::remove(old, ec);
    write_atomically(f.scenario, r.scenario);
  }
  const nlohmann::json j{{"sweep_file", plan.sweep_file.string()},
                         {"parameters", plan.parameters},
                         {"metrics", plan.metrics},
                         {"server", plan.options.server.string()},
                         {"until_done", plan.options.until_done},
                         {"events", plan.options.events},
                         {"runs", runs}};
  write_atomically(dir / "sweep.json", j.dump(1) + "\n");
}

Plan read_plan(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "sweep.json";
  const std::string text = read_text(file);
  if (text.empty()) throw std::runtime_error(file.string() + ": cannot read (is " + dir.string() + " a sweep's output folder?)");
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    Plan p;
    p.sweep_file = j.at("sweep_file").get<std::string>();
    p.parameters = j.at("parameters").get<std::vector<std::string>>();
    p.metrics = j.at("metrics").get<std::vector<std::string>>();
    p.options.server = j.at("server").get<std::string>();
    p.options.until_done = j.at("until_done").get<bool>();
    p.options.events = j.at("events").get<bool>();
    for (const auto& r : j.at("runs")) {
      RunDef d;
      d.name = r.at("name").get<std::string>();
      d.values = r.at("values").get<std::vector<std::string>>();
      d.seed = r.at("seed").get<std::uint64_t>();
      if (d.values.size() != p.parameters.size()) throw std::runtime_error("run " + d.name + std::string(" has ") + std::to_string(d.values.size()) + " values");
      p.runs.push_back(std::move(d));
    }
    return p;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not a sweep plan: " + e.what());
  }
}

const char* to_string(RunState s) {
  switch (s) {
    case RunState::pending: return "pending";
    case RunState::done: return "done";
    case RunState::expect_failed: return "expect failed";
    case RunState::failed: return "failed";
  }
  return "?";
}

bool report_is_whole(const std::filesystem::path& report) {
  const std::string text = read_text(report);
  if (text.empty()) return false;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  // A run stopped by a signal writes its report too, marked interrupted: not a whole run.
  return j.is_object() && j.contains("scenario") && j.contains("expect_failed") && j.value("interrupted", nlohmann::json()).is_null();
}

RunStatus run_status(const std::filesystem::path& dir, const std::string& name) {
  const RunFiles f = run_files(dir, name);
  RunStatus s;
  const std::string exit = read_text(f.exit);
  if (exit.empty()) return s;  // pending, or running
  std::istringstream in(exit);
  std::string word;
  int code = -1;
  in >> word >> code >> s.wall_s;
  s.exit = word + std::string(" ") + std::to_string(code);
  if (word == "exit" && (code == 0 || code == 1) && report_is_whole(f.report)) s.state = code == 0 ? RunState::done : RunState::expect_failed;
  else s.state = RunState::failed;
  return s;
}

void write_exit(const RunFiles& files, const std::string& exit, double wall_s) {
  std::ostringstream os;
  os << exit << " " << wall_s << "\n";
  write_atomically(files.exit, os.str());
}

}  // namespace autodrone::sweep
