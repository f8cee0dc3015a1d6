#include "autodrone/sweep/collect.hpp"

#include "autodrone/draw/plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace autodrone::sweep {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string stem_part(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '[' || c == ']') continue;
    const char k = std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
    if (k != '_' || out.empty() || out.back() != '_') out += k;
  }
  return out;
}

std::optional<double> as_number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> report_metric(const nlohmann::json& report, const std::string& metric) {
  const nlohmann::json* at = &report;
  std::stringstream ss(metric);
  for (std::string key; std::getline(ss, key, '.');) {
    if (!at->is_object() || !at->contains(key)) return std::nullopt;
    at = &(*at)[key];
  }
  if (!at->is_number()) return std::nullopt;
  return at->get<double>();
}

Collection collect(const std::filesystem::path& dir, const Plan& plan) {
  Collection c;
  std::map<std::vector<std::string>, std::size_t> point_of;
  std::vector<std::vector<std::vector<double>>> samples;  // point, metric, run
  for (const RunDef& r : plan.runs) {
    RunRow row;
    row.name = r.name, row.values = r.values, row.seed = r.seed;
    const RunStatus st = run_status(dir, r.name);
    row.state = st.state, row.exit = st.exit;
    row.metrics.assign(plan.metrics.size(), std::nullopt);
    if (st.state == RunState::done || st.state == RunState::expect_failed) {
      std::ifstream in(run_files(dir, r.name).report);
      const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
      for (std::size_t m = 0; m < plan.metrics.size(); ++m) row.metrics[m] = report_metric(report, plan.metrics[m]);
    }
    auto [it, fresh] = point_of.try_emplace(r.values, c.points.size());
    if (fresh) {
      c.points.push_back({r.values, 0, std::vector<Spread>(plan.metrics.size())});
      samples.emplace_back(plan.metrics.size());
    }
    PointRow& p = c.points[it->second];
    p.runs += row.state == RunState::done || row.state == RunState::expect_failed;
    for (std::size_t m = 0; m < plan.metrics.size(); ++m)
      if (row.metrics[m]) samples[it->second][m].push_back(*row.metrics[m]);
    c.runs.push_back(std::move(row));
  }
  for (std::size_t p = 0; p < c.points.size(); ++p)
    for (std::size_t m = 0; m < plan.metrics.size(); ++m) {
      const std::vector<double>& v = samples[p][m];
      Spread& s = c.points[p].metrics[m];
      s.n = static_cast<int>(v.size());
      if (v.empty()) continue;
      double sum = 0;
      for (double x : v) sum += x;
      s.mean = sum / static_cast<double>(v.size());
      double sq = 0;
      for (double x : v) sq += (x - s.mean) * (x - s.mean);
      s.sd = v.size() > 1 ? std::sqrt(sq / static_cast<double>(v.size() - 1)) : 0.0;
      s.min = *std::min_element(v.begin(), v.end()), s.max = *std::max_element(v.begin(), v.end());
    }
  return c;
}

void write_tables(const std::filesystem::path& dir, const Plan& plan, const Collection& c) {
  {
    std::ofstream out(dir / "runs.csv", std::ios::trunc);
    out << "run";
    for (const std::string& p : plan.parameters) out << "," << csv_field(p);
    out << ",seed,state,exit";
    for (const std::string& m : plan.metrics) out << "," << csv_field(m);
    out << "\n";
    for (const RunRow& r : c.runs) {
      out << csv_field(r.name);
      for (const std::string& v : r.values) out << "," << csv_field(v);
      out << "," << r.seed << "," << csv_field(to_string(r.state)) << "," << csv_field(r.exit);
      for (const auto& m : r.metrics) out << "," << (m ? number(*m) : "");
      out << "\n";
    }
    if (!out.flush()) throw std::runtime_error((dir / "runs.csv").string() + ": cannot write");
  }
  std::ofstream out(dir / "summary.csv", std::ios::trunc);
  for (const std::string& p : plan.parameters) out << csv_field(p) << ",";
  out << "runs";
  for (const std::string& m : plan.metrics) out << "," << m << "_mean," << m << "_sd," << m << "_min," << m << "_max";
  out << "\n";
  for (const PointRow& p : c.points) {
    for (const std::string& v : p.values) out << csv_field(v) << ",";
    out << p.runs;
    for (const Spread& s : p.metrics) {
      if (s.n == 0) out << ",,,,";
      else out << "," << number(s.mean) << "," << number(s.sd) << "," << number(s.min) << "," << number(s.max);
    }
    out << "\n";
  }
  if (!out.flush()) throw std::runtime_error((dir / "summary.csv").string() + ": cannot write");
}

std::string plot(const std::filesystem::path& dir, const Plan& plan, const Collection& c, const std::string& metric, const std::string& by) {
  const auto mit = std::find(plan.metrics.begin(), plan.metrics.end(), metric);
  if (mit == plan.metrics.end()) throw std::runtime_error("--metric " + metric + ": not one of the sweep's metrics");
  const std::size_t m = static_cast<std::size_t>(mit - plan.metrics.begin());
  draw::ChartDef chart;
  chart.y_label = metric;
  chart.title = metric + " (mean of the seeds, bars: +-1 sd)";
  chart.legend_outside = true;
  // x: the parameter's values in the plan's order; numbers get a numeric axis.
  std::vector<std::string> xs;
  std::size_t k = plan.parameters.size();
  if (!plan.parameters.empty()) {
    const auto pit = std::find(plan.parameters.begin(), plan.parameters.end(), by);
    if (pit == plan.parameters.end()) throw std::runtime_error("--by " + by + ": not one of the sweep's parameters");
    k = static_cast<std::size_t>(pit - plan.parameters.begin());
    for (const PointRow& p : c.points)
      if (std::find(xs.begin(), xs.end(), p.values[k]) == xs.end()) xs.push_back(p.values[k]);
    chart.x_label = by;
  } else {
    xs = {"(base)"};
    chart.x_label = "the base scenario";
  }
  bool numeric = true;
  for (const std::string& x : xs) numeric = numeric && as_number(x).has_value();
  if (!numeric) chart.x_categories = xs;
  // A line per combination of the other parameters.
  std::map<std::vector<std::string>, std::size_t> line_of;
  for (const PointRow& p : c.points) {
    std::vector<std::string> others;
    std::string label;
    for (std::size_t i = 0; i < p.values.size(); ++i)
      if (i != k) others.push_back(p.values[i]), label += (label.empty() ? "" : ", ") + plan.parameters[i] + "=" + p.values[i];
    auto [it, fresh] = line_of.try_emplace(others, chart.series.size());
    if (fresh) chart.series.push_back({label, draw::palette(static_cast<int>(chart.series.size())), {}, {}});
    const Spread& s = p.metrics[m];
    if (s.n == 0) continue;
    const std::string xv = k < p.values.size() ? p.values[k] : xs[0];
    const double x = numeric ? *as_number(xv) : static_cast<double>(std::find(xs.begin(), xs.end(), xv) - xs.begin());
    chart.series[it->second].points.push_back({x, s.mean});
    chart.series[it->second].spread.push_back({s.mean - s.sd, s.mean + s.sd});
  }
  for (draw::Series& s : chart.series) {  // drawn left to right
    std::vector<std::size_t> order(s.points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.points[a].first < s.points[b].first; });
    draw::Series sorted = s;
    for (std::size_t i = 0; i < order.size(); ++i) sorted.points[i] = s.points[order[i]], sorted.spread[i] = s.spread[order[i]];
    s = sorted;
  }
  draw::Canvas canvas(900, 440);
  draw::draw_chart(canvas, chart, 0, 0, 900, 440);
  const std::string stem = stem_part(metric) + "-vs-" + stem_part(k < plan.parameters.size() ? by : std::string("base"));
  draw::write_plot(canvas, (dir / stem).string());
  return stem;
}

}  // namespace autodrone::sweep
