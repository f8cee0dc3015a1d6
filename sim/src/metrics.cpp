// Room: metrics (see metrics.hpp), and the expect: checks.
#include "metrics.hpp"

#include "airspace.hpp"
#include "events.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace autodrone::sim {
namespace {

constexpr double kHistogramLow = 0.1;   // us: the first bin's lower edge
constexpr double kHistogramRatio = 1.02;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

void PlannerClock::add(double us) {
  calls_us.push_back(us);
  const double b = us > kHistogramLow ? std::log(us / kHistogramLow) / std::log(kHistogramRatio) : 0.0;
  ++histogram[static_cast<std::size_t>(std::clamp(b, 0.0, static_cast<double>(kBins - 1)))];
}

double PlannerClock::quantile(double q) const {
  if (calls_us.empty()) return 0;
  // The same rank as percentile() takes of the sorted calls.
  const auto rank = std::min(calls_us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(calls_us.size())));
  std::size_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += histogram[static_cast<std::size_t>(b)];
    if (seen > rank) return kHistogramLow * std::pow(kHistogramRatio, b + 0.5);  // the bin's middle
  }
  return kHistogramLow * std::pow(kHistogramRatio, kBins);
}

void count_collisions(State& st, const std::vector<Contact>& contacts) {
  for (const Contact& c : contacts) {
    ++st.counters.collisions;
    const Drone& d = st.drones[static_cast<std::size_t>(c.drone)];
    emit(st, EventType::collision, c.drone, d.view.order, c.other_drone >= 0 ? "with drone " + std::to_string(c.other_drone) : "with an obstacle",
         d.view.position);
  }
}

void check_separation(const ScenarioDef& sc, State& st) {
  const double min_sep = 2 * sc.drone.radius + sc.clearance;
  std::vector<std::pair<int, int>> close_now;
  for (const Drone& a : st.drones) {
    if (!st.physics.drone_enabled(a.view.id)) continue;
    for_each_drone_near(st, a.view.position, min_sep, [&](const Drone& b) {
      if (b.view.id <= a.view.id || !st.physics.drone_enabled(b.view.id) || a.layer != b.layer) return;
      if ((a.view.position - b.view.position).norm() < min_sep) close_now.emplace_back(a.view.id, b.view.id);
    });
  }
  std::sort(close_now.begin(), close_now.end());
  for (auto [i, j] : close_now)
    if (!std::binary_search(st.separated.begin(), st.separated.end(), std::make_pair(i, j))) {
      ++st.counters.separation_losses;
      const Drone& a = st.drones[static_cast<std::size_t>(i)];
      emit(st, EventType::separation_lost, i, a.view.order, "with drone " + std::to_string(j), a.view.position);
    }
  st.separated = std::move(close_now);
}

JourneyMetrics record_journey(const ScenarioDef& sc, State& st, const Drone& d, const Vec2& from, const Vec2& to) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < sc.layers.size(); ++k) {
    const planner::PlanResult opt = global_planner(sc, st, static_cast<int>(k)).plan(from, to);
    if (opt.found()) best = std::min(best, opt.length);
  }
  JourneyMetrics j{d.view.id, d.view.order, d.outbound, static_cast<int>(d.stops.size()), d.replans, d.flown, 0, 1.0};
  if (std::isfinite(best) && best > 0) { j.optimum_m = best; j.greedy_ratio = d.flown / best; }
  st.journeys.push_back(j);
  return j;
}

void record_delivery(const ScenarioDef& sc, State& st, Drone& d) {
  Order& o = st.orders[static_cast<std::size_t>(d.order)];
  o.state = OrderState::delivered;
  o.m.delivered = true;
  o.m.flight_s = st.now - o.takeoff_time;
  o.m.distance_m = d.flown;
  o.m.stops = static_cast<int>(d.stops.size());
  o.m.replans = d.replans;
  o.m.on_time = !o.def.deadline || st.now <= *o.def.deadline;
  o.m.greedy_ratio = record_journey(sc, st, d, sc.bases[static_cast<std::size_t>(d.view.base)].position, o.def.destination).greedy_ratio;
  ++st.counters.delivered;
  st.counters.delivered_on_time += o.m.on_time;
  emit(st, EventType::delivered, d.view.id, o.def.id, o.m.on_time ? "on time" : "late", d.view.position);
}

Counters current_counters(const State& st) {
  Counters c = st.counters;
  c.sim_time = st.now;
  c.steps = st.step_count;
  c.pending = c.orders - c.delivered - c.rejected;
  c.on_time_rate = c.delivered ? static_cast<double>(c.delivered_on_time) / c.delivered : 1.0;
  c.deliveries_per_hour = st.now > 0 ? c.delivered * 3600.0 / st.now : 0.0;
  c.planner_calls = st.planner_clock.calls_us.size();
  c.planner_us_p99 = st.planner_clock.quantile(0.99);
  return c;
}

Metrics full_metrics(const State& st) {
  Metrics m;
  m.sim_time = st.now;
  m.layer_choices = st.layer_choices;
  m.steps = st.step_count;
  m.collisions = st.counters.collisions;
  m.separation_losses = st.counters.separation_losses;
  m.failures = st.counters.failures;
  m.injected_failures = st.counters.injected_failures;
  int on_time = 0;
  double ratio_sum = 0;
  for (const Order& o : st.orders) {
    if (!o.released) continue;
    ++m.orders;
    if (o.state == OrderState::delivered) {
      ++m.delivered;
      on_time += o.m.on_time;
      ratio_sum += o.m.greedy_ratio;
      m.greedy_ratio_max = std::max(m.greedy_ratio_max, o.m.greedy_ratio);
    } else if (o.state == OrderState::rejected) {
      ++m.rejected;
    } else {
      ++m.pending;
    }
    m.per_order.push_back(o.m);
  }
  m.on_time_rate = m.delivered ? static_cast<double>(on_time) / m.delivered : 1.0;
  m.greedy_ratio_mean = m.delivered ? ratio_sum / m.delivered : 0.0;
  m.deliveries_per_hour = st.now > 0 ? m.delivered * 3600.0 / st.now : 0.0;
  double busy = 0;
  for (const Drone& d : st.drones) busy += d.busy_time;
  m.utilisation = st.now > 0 && !st.drones.empty() ? busy / (st.now * static_cast<double>(st.drones.size())) : 0.0;
  m.replans_by_reason = st.replans_by_reason;
  m.journeys = st.journeys;
  m.planner_calls = st.planner_clock.calls_us.size();
  m.planner_us_p50 = percentile(st.planner_clock.calls_us, 0.5);
  m.planner_us_p99 = percentile(st.planner_clock.calls_us, 0.99);
  return m;
}

std::vector<std::string> check_expectations(const ExpectDef& e, const Metrics& m, const RunFigures* run) {
  std::vector<std::string> failed;
  char buf[160];
  if (e.all_settled && m.delivered + m.rejected != m.orders) {
    std::snprintf(buf, sizeof buf, "all_settled: %d of %d orders neither delivered nor rejected", m.orders - m.delivered - m.rejected, m.orders);
    failed.push_back(buf);
  }
  if (run && e.min_real_time_factor && run->real_time_factor < *e.min_real_time_factor) {
    std::snprintf(buf, sizeof buf, "min_real_time_factor: %.1f < %.1f", run->real_time_factor, *e.min_real_time_factor);
    failed.push_back(buf);
  }
  if (run && e.max_memory_mb && run->peak_memory_mb > *e.max_memory_mb) {
    std::snprintf(buf, sizeof buf, "max_memory_mb: peak %.0f MB > %.0f MB", run->peak_memory_mb, *e.max_memory_mb);
    failed.push_back(buf);
  }
  if (e.all_delivered && (m.delivered != m.orders)) {
    std::snprintf(buf, sizeof buf, "all_delivered: %d of %d orders delivered", m.delivered, m.orders);
    failed.push_back(buf);
  }
  if (e.max_collisions && m.collisions > *e.max_collisions) failed.push_back("max_collisions: " + std::to_string(m.collisions) + " collisions");
  if (e.max_separation_losses && m.separation_losses > *e.max_separation_losses)
    failed.push_back("max_separation_losses: " + std::to_string(m.separation_losses) + " losses");
  if (e.max_failures && m.failures - m.injected_failures > *e.max_failures)
    failed.push_back("max_failures: " + std::to_string(m.failures - m.injected_failures) + " drones failed on their own");
  if (e.min_on_time_rate && m.on_time_rate < *e.min_on_time_rate) {
    std::snprintf(buf, sizeof buf, "min_on_time_rate: %.3f < %.3f", m.on_time_rate, *e.min_on_time_rate);
    failed.push_back(buf);
  }
  if (e.max_greedy_ratio && m.greedy_ratio_max > *e.max_greedy_ratio) {
    std::snprintf(buf, sizeof buf, "max_greedy_ratio: %.3f > %.3f", m.greedy_ratio_max, *e.max_greedy_ratio);
    failed.push_back(buf);
  }
  if (e.min_delivered && m.delivered < *e.min_delivered)
    failed.push_back("min_delivered: " + std::to_string(m.delivered) + " < " + std::to_string(*e.min_delivered));
  return failed;
}

}  // namespace autodrone::sim
