#include "autodrone/sweep/sweep.hpp"

#include "autodrone/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace autodrone::sweep {
namespace {

[[noreturn]] void fail(const std::string& source, const YAML::Node& node, const std::string& field, const std::string& reason) {
  std::ostringstream os;
  os << source;
  const YAML::Mark m = node.Mark();
  if (!m.is_null() && m.line >= 0) os << ":" << m.line + 1 << ":" << m.column + 1;
  os << ": " << (field.empty() ? "(top level)" : field) << ": " << reason;
  throw SweepError(os.str());
}

std::string flow_text(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// One step of a key path: a mapping key, or an index into a list.
struct Step {
  std::string key;
  int index = -1;  // >= 0: a list index
};

// "bases[0].drones" -> bases, [0], drones; empty on a malformed path. A piece
// is a name (a letter or _, then letters, digits, _) and any number of [N].
std::vector<Step> parse_path(const std::string& path) {
  auto letter = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  std::vector<Step> steps;
  std::size_t i = 0;
  for (;;) {
    if (i >= path.size() || !letter(path[i])) return {};
    const std::size_t start = i;
    while (i < path.size() && (letter(path[i]) || digit(path[i]))) ++i;
    steps.push_back({path.substr(start, i - start)});
    while (i < path.size() && path[i] == '[') {
      const std::size_t first = ++i;
      while (i < path.size() && digit(path[i])) ++i;
      if (i == first || i >= path.size() || path[i] != ']' || i - first > 6) return {};
      steps.push_back({"", std::stoi(path.substr(first, i - first))});
      ++i;
    }
    if (i == path.size()) return steps;
    if (path[i] != '.') return {};
    ++i;
  }
}

// Sets the value at `path` in `root` (a copy of the base), making missing
// mappings on the way. Returns why it cannot, or empty.
std::string set_path(YAML::Node root, const std::string& path, const YAML::Node& value) {
  const std::vector<Step> steps = parse_path(path);
  YAML::Node at = root;
  std::string where;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    const bool last = i + 1 == steps.size();
    if (s.index >= 0) {
      if (!at.IsSequence()) return (where.empty() ? "the base" : where) + " is not a list in the base scenario";
      if (static_cast<std::size_t>(s.index) >= at.size())
        return where + std::string("[") + std::to_string(s.index) + "]: the base scenario's " + where + std::string(" has ") + std::to_string(at.size()) + " entries";
      where += std::string("[") + std::to_string(s.index) + "]";
      if (last) { at[static_cast<std::size_t>(s.index)] = YAML::Clone(value); return {}; }
      at.reset(at[static_cast<std::size_t>(s.index)]);
    } else {
      if (at.IsNull()) at = YAML::Node(YAML::NodeType::Map);
      if (!at.IsMap()) return (where.empty() ? "the base" : where) + " is not a mapping in the base scenario";
      where += (where.empty() ? "" : ".") + s.key;
      if (last) { at[s.key] = YAML::Clone(value); return {}; }
      if (!at[s.key]) {
        if (steps[i + 1].index >= 0) return where + ": the base scenario has no such list";
        at[s.key] = YAML::Node(YAML::NodeType::Map);
      }
      YAML::Node next = at[s.key];
      at.reset(next);
    }
  }
  return {};
}

// The scenario's file references (map.png, map.movingai) are relative to its
// own folder: rewritten relative to where the run's file will be.
void rebase_files(YAML::Node root, const std::filesystem::path& from, const std::filesystem::path& to) {
  YAML::Node map = root["map"];
  if (!map || !map.IsMap()) return;
  for (const char* key : {"png", "movingai"}) {
    if (!map[key] || !map[key].IsScalar()) continue;
    const std::filesystem::path file = std::filesystem::absolute(from / map[key].Scalar()).lexically_normal();
    const std::filesystem::path rel = file.lexically_relative(std::filesystem::absolute(to).lexically_normal());
    map[key] = (rel.empty() ? file : rel).generic_string();
  }
}

std::string scenario_text(const YAML::Node& root, const std::string& header) {
  YAML::Emitter e;
  e << root;
  return header + e.c_str() + "\n";
}

}  // namespace

const std::vector<std::string>& known_metrics() {
  static const std::vector<std::string> names{
      "orders", "delivered", "rejected", "pending", "collisions", "separation_losses", "failures", "injected_failures",
      "deliveries_per_hour", "utilisation", "on_time_rate", "energy_wh", "energy_wh_per_delivery", "greedy_ratio_mean",
      "greedy_ratio_max", "greedy_ratio_p50", "greedy_ratio_p95", "sim_time_s", "steps", "wall_time_s", "real_time_factor",
      "peak_memory_mb", "planner.calls", "planner.us_p50", "planner.us_p99"};
  return names;
}

SweepDef load_sweep(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SweepError(file.string() + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  SweepDef s = parse_sweep(ss.str(), file.string(), file.parent_path());
  s.file = file;
  return s;
}

SweepDef parse_sweep(const std::string& text, const std::string& source, const std::filesystem::path& dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source;
    if (!e.mark.is_null()) os << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    os << ": " << e.msg;
    throw SweepError(os.str());
  }
  if (!root.IsMap()) fail(source, root, "", "expected a mapping with base:, vary:, seeds: and metrics:");
  for (const auto& kv : root) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (k != "base" && k != "vary" && k != "seeds" && k != "metrics")
      fail(source, kv.first, k, "unknown field (expected one of: base, vary, seeds, metrics)");
  }
  SweepDef s;
  s.file = source;
  if (!root["base"] || !root["base"].IsScalar()) fail(source, root["base"] ? root["base"] : root, "base", "needs the base scenario's file, relative to the sweep file");
  s.base = dir / root["base"].Scalar();
  if (root["vary"]) {
    const YAML::Node vary = root["vary"];
    if (!vary.IsMap()) fail(source, vary, "vary", "expected a mapping of scenario key paths to lists of values");
    std::set<std::string> seen;
    for (const auto& kv : vary) {
      if (!kv.first.IsScalar()) fail(source, kv.first, "vary", "a key must be a scenario key path such as bases[0].drones");
      Parameter p;
      p.path = kv.first.Scalar();
      p.line = kv.first.Mark().line + 1, p.column = kv.first.Mark().column + 1;
      const std::string field = "vary." + p.path;
      const std::vector<Step> steps = parse_path(p.path);
      if (steps.empty()) fail(source, kv.first, field, "not a key path (expected names joined by '.', with [N] for a list entry, e.g. bases[0].drones)");
      if (steps.front().key == "seed") fail(source, kv.first, field, "the seed is varied by seeds:, not in vary:");
      if (steps.front().key == "name") fail(source, kv.first, field, "the name is made per run; vary something else");
      if (!seen.insert(p.path).second) fail(source, kv.first, field, "given twice");
      if (!kv.second.IsSequence() || kv.second.size() == 0) fail(source, kv.second, field, "expected a non-empty list of values");
      std::set<std::string> distinct;
      for (const YAML::Node& v : kv.second) {
        p.values.push_back(flow_text(v));
        if (!distinct.insert(p.values.back()).second) fail(source, v, field, "the value " + p.values.back() + " is given twice");
      }
      s.vary.push_back(std::move(p));
    }
  }
  if (root["seeds"]) {
    const YAML::Node seeds = root["seeds"];
    if (!seeds.IsSequence() || seeds.size() == 0) fail(source, seeds, "seeds", "expected a non-empty list of whole numbers");
    std::set<std::uint64_t> distinct;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const std::string field = std::string("seeds[") + std::to_string(i) + "]";
      long long v = -1;
      try {
        v = seeds[i].as<long long>();
      } catch (const YAML::Exception&) {
        fail(source, seeds[i], field, "expected a whole number");
      }
      if (v < 0 || v > 2147483647) fail(source, seeds[i], field, "must be in [0, 2147483647]");
      if (!distinct.insert(static_cast<std::uint64_t>(v)).second) fail(source, seeds[i], field, std::string("the seed ") + std::to_string(v) + " is given twice");
      s.seeds.push_back(static_cast<std::uint64_t>(v));
    }
  }
  if (root["metrics"]) {
    const YAML::Node metrics = root["metrics"];
    if (!metrics.IsSequence() || metrics.size() == 0) fail(source, metrics, "metrics", "expected a non-empty list of report fields");
    const auto& known = known_metrics();
    for (std::size_t i = 0; i < metrics.size(); ++i) {
      const std::string field = std::string("metrics[") + std::to_string(i) + "]";
      if (!metrics[i].IsScalar()) fail(source, metrics[i], field, "expected a report field's name");
      const std::string m = metrics[i].Scalar();
      if (std::find(known.begin(), known.end(), m) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(source, metrics[i], field, "unknown metric '" + m + "' (expected one of: " + list + ")");
      }
      if (std::find(s.metrics.begin(), s.metrics.end(), m) != s.metrics.end()) fail(source, metrics[i], field, "given twice");
      s.metrics.push_back(m);
    }
  } else {
    s.metrics = {"delivered", "on_time_rate", "real_time_factor", "energy_wh"};
  }
  return s;
}

std::string run_name(const std::vector<Parameter>& vary, const std::vector<std::string>& values, std::uint64_t seed) {
  auto clean = [](const std::string& text) {
    std::string out;
    for (char c : text) {
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-') out += c;
      else if ((c == ',' || c == ' ' || c == ':') && !out.empty() && out.back() != '-') out += '-';
    }
    while (!out.empty() && out.back() == '-') out.pop_back();
    return out.empty() ? std::string("x") : out;
  };
  std::string name;
  for (std::size_t i = 0; i < vary.size(); ++i) name += clean(vary[i].path) + "=" + clean(values[i]) + "_";
  name += std::string("seed=") + std::to_string(seed);
  if (name.size() > 150) {
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string>{}(name));
    name = name.substr(0, 120) + "_" + hash;
  }
  return name;
}

std::vector<RunDef> make_runs(const SweepDef& sweep, const std::filesystem::path& runs_dir) {
  YAML::Node base;
  std::string base_text;
  {
    std::ifstream in(sweep.base, std::ios::binary);
    if (!in) throw SweepError(sweep.file.string() + ": base: " + sweep.base.string() + ": cannot open");
    std::stringstream ss;
    ss << in.rdbuf();
    base_text = ss.str();
  }
  const std::filesystem::path base_dir = sweep.base.parent_path();
  try {
    sim::parse_scenario(base_text, sweep.base.string(), base_dir);
    base = YAML::Load(base_text);
  } catch (const std::exception& e) {
    throw SweepError(sweep.file.string() + ": base: the base scenario is bad: " + e.what());
  }
  const std::string src = sweep.file.string();
  // Each value alone on the base first, so that an error names its line.
  for (const Parameter& p : sweep.vary)
    for (const std::string& v : p.values) {
      YAML::Node root = YAML::Clone(base);
      const std::string why = set_path(root, p.path, YAML::Load(v));
      std::ostringstream where;
      where << src << ":" << p.line << ":" << p.column << ": vary." << p.path;
      if (!why.empty()) throw SweepError(where.str() + ": " + why);
      try {
        sim::parse_scenario(scenario_text(root, ""), sweep.base.string() + " with " + p.path + " = " + v, base_dir);
      } catch (const std::exception& e) {
        throw SweepError(where.str() + ": the value " + v + " makes a bad scenario: " + e.what());
      }
    }
  // The product, last parameter fastest, seeds innermost.
  std::vector<RunDef> runs;
  std::vector<std::size_t> at(sweep.vary.size(), 0);
  const std::vector<std::uint64_t> seeds = sweep.seeds.empty() ? std::vector<std::uint64_t>{base["seed"] ? base["seed"].as<std::uint64_t>() : 1}
                                                                : sweep.seeds;
  std::set<std::string> names;
  for (bool more = true; more;) {
    std::vector<std::string> values;
    for (std::size_t i = 0; i < at.size(); ++i) values.push_back(sweep.vary[i].values[at[i]]);
    for (std::uint64_t seed : seeds) {
      RunDef r;
      r.values = values, r.seed = seed;
      r.name = run_name(sweep.vary, values, seed);
      for (int k = 2; !names.insert(r.name).second; ++k) r.name = run_name(sweep.vary, values, seed) + std::string("_") + std::to_string(k);
      YAML::Node root = YAML::Clone(base);
      std::string header = "# Made by autodrone-sweep from " + sweep.file.string() + ": " + sweep.base.filename().string();
      for (std::size_t i = 0; i < values.size(); ++i) {
        set_path(root, sweep.vary[i].path, YAML::Load(values[i]));
        header += (i ? ", " : " with ") + sweep.vary[i].path + " = " + values[i];
      }
      header += std::string(", seed ") + std::to_string(seed) + "\n";
      root["seed"] = seed;
      root["name"] = r.name;
      rebase_files(root, base_dir, runs_dir);
      r.scenario = scenario_text(root, header);
      const std::filesystem::path file = runs_dir / (r.name + ".yaml");
      try {
        sim::parse_scenario(r.scenario, file.string(), runs_dir);
      } catch (const std::exception& e) {
        throw SweepError(src + ": the run " + r.name + " makes a bad scenario: " + e.what());
      }
      runs.push_back(std::move(r));
    }
    more = false;
    for (std::size_t i = at.size(); i-- > 0;) {
      if (++at[i] < sweep.vary[i].values.size()) { more = true; break; }
      at[i] = 0;
    }
  }
  return runs;
}

}  // namespace autodrone::sweep
