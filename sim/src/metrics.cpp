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

namespace {

// Pairs (drone, other) that hold now; those not in `before` began this step.
template <class Emit>
void count_begun(std::vector<std::pair<int, int>>& now, std::vector<std::pair<int, int>>& before, int& counter, Emit&& emit_one) {
  std::sort(now.begin(), now.end());
  now.erase(std::unique(now.begin(), now.end()), now.end());
  for (const auto& p : now)
    if (!std::binary_search(before.begin(), before.end(), p)) {
      ++counter;
      emit_one(p);
    }
  before = std::move(now);
}

// Distance from p to the axis-aligned box centred at c with half extents (hx, hy), m (0 inside).
double box_gap(const Vec2& p, const Vec2& c, double hx, double hy) {
  return std::hypot(std::max(0.0, std::abs(p.x() - c.x()) - hx), std::max(0.0, std::abs(p.y() - c.y()) - hy));
}

}  // namespace

void check_conflicts(const ScenarioDef& sc, State& st) {
  // Paths run at exactly the clearance from buildings; Box2D's single-precision
  // positions stray from them by millimetres, which is not a loss.
  constexpr double kPositionTolerance = 0.05;  // m
  const double r = sc.drone.radius, sep = 2 * r + sc.clearance, keep = r + sc.clearance - kPositionTolerance;
  auto airborne = [&](const Drone& d) { return active(d.view.phase) && d.view.altitude > 0; };
  // Box2D sees a drone's contacts while it flies in the plane of its layer (never on planes: see set_layer).
  auto in_plane = [&](const Drone& d) { return st.physics.drone_enabled(d.view.id) && sc.layer_choice != LayerChoice::planes; };
  std::vector<std::pair<int, int>> separated, touching, near_obstacle, hitting;
  // Other is the moving obstacle's index, or -1 for the static obstacles.
  for (const Drone& a : st.drones) {
    if (!airborne(a)) continue;
    for_each_drone_near(st, a.view.position, sep, [&](const Drone& b) {
      if (b.view.id <= a.view.id || !airborne(b)) return;
      const double h = (a.view.position - b.view.position).norm(), v = std::abs(a.view.altitude - b.view.altitude);
      if (h < sep && v < sc.vertical_separation) separated.emplace_back(a.view.id, b.view.id);
      const bool box2d_sees = in_plane(a) && in_plane(b) && a.layer == b.layer;
      if (!box2d_sees && h < 2 * r && v < 2 * r) touching.emplace_back(a.view.id, b.view.id);
    });
    // The buildings: the blocked cells within reach, taller than the drone.
    const planner::Grid& g = st.truth;
    const double c = g.cell_size();
    const Vec2 p = a.view.position;
    double gap = std::numeric_limits<double>::infinity();
    for (int y = static_cast<int>(std::floor((p.y() - keep) / c)); y <= static_cast<int>(std::floor((p.y() + keep) / c)); ++y)
      for (int x = static_cast<int>(std::floor((p.x() - keep) / c)); x <= static_cast<int>(std::floor((p.x() + keep) / c)); ++x)
        if (g.inside(x, y) && g.blocked(x, y) && g.obstacle_height(x, y) > a.view.altitude)
          gap = std::min(gap, box_gap(p, Vec2((x + 0.5) * c, (y + 0.5) * c), c / 2, c / 2));
    if (gap < keep) near_obstacle.emplace_back(a.view.id, -1);
    if (gap < r && !in_plane(a)) hitting.emplace_back(a.view.id, -1);
  }
  for (std::size_t k = 0; k < st.moving.size(); ++k) {
    const Moving& m = st.moving[k];
    const double hx = m.def.width / 2, hy = m.def.depth / 2;
    for_each_drone_near(st, m.pos, std::hypot(hx, hy) + keep, [&](const Drone& a) {
      if (!airborne(a) || a.view.altitude >= m.def.height) return;
      const double gap = box_gap(a.view.position, m.pos, hx, hy);
      if (gap < keep) near_obstacle.emplace_back(a.view.id, static_cast<int>(k));
      if (gap < r && !in_plane(a)) hitting.emplace_back(a.view.id, static_cast<int>(k));
    });
  }
  auto obstacle_name = [&](int k) { return k < 0 ? std::string("with an obstacle") : "with moving obstacle " + st.moving[static_cast<std::size_t>(k)].def.name; };
  auto at = [&](int id) -> const Drone& { return st.drones[static_cast<std::size_t>(id)]; };
  count_begun(separated, st.separated, st.counters.separation_losses, [&](const std::pair<int, int>& q) {
    emit(st, EventType::separation_lost, q.first, at(q.first).view.order, "with drone " + std::to_string(q.second), at(q.first).view.position);
  });
  count_begun(near_obstacle, st.near_obstacle, st.counters.separation_losses, [&](const std::pair<int, int>& q) {
    emit(st, EventType::separation_lost, q.first, at(q.first).view.order, obstacle_name(q.second), at(q.first).view.position);
  });
  count_begun(touching, st.touching, st.counters.collisions, [&](const std::pair<int, int>& q) {
    emit(st, EventType::collision, q.first, at(q.first).view.order, "with drone " + std::to_string(q.second) + " (3D)", at(q.first).view.position);
  });
  count_begun(hitting, st.hitting, st.counters.collisions, [&](const std::pair<int, int>& q) {
    emit(st, EventType::collision, q.first, at(q.first).view.order, obstacle_name(q.second) + " (3D)", at(q.first).view.position);
  });
}

JourneyMetrics record_journey(const ScenarioDef& sc, State& st, const Drone& d, const Vec2& from, const Vec2& to) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < sc.layers.size(); ++k) {
    const planner::PlanResult opt = plan_or_throw(global_planner(sc, st, static_cast<int>(k)), from, to);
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
  m.energy_wh = st.counters.energy_wh;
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
  std::vector<double> ratios;
  for (const OrderMetrics& o : m.per_order)
    if (o.delivered) ratios.push_back(o.greedy_ratio);
  m.greedy_ratio_p50 = percentile(ratios, 0.5);
  m.greedy_ratio_p95 = percentile(ratios, 0.95);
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
