// Room: fleet (see fleet.hpp).
#include "fleet.hpp"

#include "airspace.hpp"
#include "energy.hpp"
#include "events.hpp"
#include "flight.hpp"
#include "metrics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace autodrone::sim {

void generate_orders(const ScenarioDef& sc, State& st) {
  const OrderStreamDef& g = sc.order_stream;
  // One planning cell more than the clearance: planning inflates whole cells.
  const double room = sc.drone.radius + sc.clearance + st.truth.cell_size() / st.refine;
  constexpr int kTries = 1000;      // random points for one destination
  // The stream is refused once more than 9 destinations, and more than 1 in
  // 100 of those drawn, have missed.
  constexpr int kMissesAllowed = 9;
  int misses = 0;
  double t = g.start;
  for (int i = 0; i < g.count; ++i) {
    t += -std::log(1 - st.rng.uniform()) * 3600.0 / g.rate_per_hour;
    Vec2 dest;
    bool found = false;
    for (int tries = 0; tries < kTries && !found; ++tries) {
      dest = {st.rng.uniform() * st.truth.width_m(), st.rng.uniform() * st.truth.height_m()};
      found = ground_free(st, dest) && clear_of_obstacles(st, dest, room);
    }
    // A rare miss keeps its last point, which the order's check rejects with
    // its reason. Misses again and again mean the map leaves (almost) no
    // room: with 0.1 % of it clear, a third of the destinations miss, with
    // 1 % one in 20 000. The stream is refused then, instead of spending
    // minutes drawing destinations no drone could take.
    if (!found && ++misses > kMissesAllowed && misses * 100 > i + 1) {
      char why[256];
      std::snprintf(why, sizeof why,
                    "%d of the first %d destinations found no point in %d random ones that is free ground %g m clear of "
                    "every obstacle (drone radius + clearance + one planning cell): the map leaves no room for generated orders",
                    misses, i + 1, kTries, room);
      throw ScenarioError(sc.source.string() + ": order_stream: " + why);
    }
    OrderDef o;
    char id[32];
    std::snprintf(id, sizeof id, "gen-%05d", i);
    o.id = id;
    o.destination = dest;
    o.payload = g.payload_min + (g.payload_max - g.payload_min) * st.rng.uniform();
    o.release = t;
    if (g.deadline_after) o.deadline = t + *g.deadline_after;
    st.orders.emplace_back(o);
  }
}

namespace {
// Metres as a person writes them: 40, 41.5.
std::string metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g m", m);
  return buf;
}
}  // namespace

std::optional<std::string> check_order(const ScenarioDef& sc, State& st, const OrderDef& o, bool* unreachable) {
  if (unreachable) *unreachable = false;
  const planner::Grid& truth = st.truth;
  if (!std::isfinite(o.destination.x()) || !std::isfinite(o.destination.y())) return "destination is not a finite point";
  if (o.destination.x() < 0 || o.destination.y() < 0 || o.destination.x() > truth.width_m() || o.destination.y() > truth.height_m())
    return "destination is outside the map";
  if (!std::isfinite(o.altitude) || o.altitude < 0) return "destination altitude must be a finite number >= 0";
  const double highest = sc.layer_choice == LayerChoice::planes ? std::max(sc.planes.ceiling, sc.layers.back()) : sc.layers.back();
  if (o.altitude >= highest)
    return "destination altitude " + metres(o.altitude) + " is not below the highest cruise altitude, " + metres(highest);
  if (const double roof = roof_at(st, o.destination); roof > o.altitude) {
    if (roof >= highest) return "destination is inside an obstacle (taller than any cruise altitude)";
    return "destination is inside an obstacle (its roof is at " + metres(roof) + ": a drop point there needs an altitude at or above it)";
  }
  if (!std::isfinite(o.payload)) return "payload is not a finite number";
  if (!(o.payload >= 0)) return "payload must be >= 0";
  if (o.payload > sc.drone.max_payload) return "payload " + std::to_string(o.payload) + " kg exceeds the drones' maximum " + std::to_string(sc.drone.max_payload) + " kg";
  if (o.deadline && !std::isfinite(*o.deadline)) return "deadline is not a finite number";
  const double usable = sc.drone.battery_wh * (1 - sc.drone.reserve);
  bool in_range = false, reachable = false;
  planner::Planner& top = global_planner(sc, st, static_cast<int>(sc.layers.size()) - 1);
  for (const BaseDef& b : sc.bases) {
    if (b.drones == 0) continue;
    if (round_trip_wh(sc, (o.destination - b.position).norm(), o.payload) > usable) continue;
    in_range = true;
    const auto t0 = std::chrono::steady_clock::now();
    const planner::PlanResult r = plan_or_throw(top, b.position, o.destination);
    st.planner_clock.add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (r.found()) { reachable = true; break; }
    if (r.status == planner::Status::invalid_endpoint) return "no drone can hover there: " + r.reason;
  }
  if (!in_range) return "beyond every drone's range from its base";
  if (!reachable) {
    if (unreachable) *unreachable = true;
    return "unreachable from every base in range";
  }
  return std::nullopt;
}

bool removal_scheduled(const ScenarioDef& sc, const State& st) {
  for (std::size_t i = st.next_timed; i < st.timed_order.size(); ++i)
    if (sc.events[st.timed_order[i]].kind == TimedEventKind::remove_obstacle) return true;
  return false;
}

namespace {
void reject(State& st, Order& o, int drone, const std::string& why, const Vec2& where) {
  o.state = OrderState::rejected;
  o.held = false;
  o.m.rejected = true;
  o.m.reason = why;
  ++st.counters.rejected;
  emit(st, EventType::order_rejected, drone, o.def.id, why, where);
}

// An order found unreachable now: held while a scheduled removal may open
// the way, else rejected.
void hold_or_reject(const ScenarioDef& sc, State& st, Order& o, int drone, const std::string& why, bool unreachable, const Vec2& where) {
  if (unreachable && removal_scheduled(sc, st)) {
    o.state = OrderState::waiting;
    o.held = true;
    emit(st, EventType::order_held, drone, o.def.id, why + ": held until a scheduled removal of an obstacle", where);
    return;
  }
  reject(st, o, drone, why, where);
}
}  // namespace

void recheck_held_orders(const ScenarioDef& sc, State& st) {
  if (st.held_checked_map == st.map_version) return;
  st.held_checked_map = st.map_version;
  for (Order& o : st.orders) {
    if (!o.held) continue;
    bool unreachable = false;
    if (auto why = check_order(sc, st, o.def, &unreachable)) {
      if (!(unreachable && removal_scheduled(sc, st))) reject(st, o, -1, *why, o.def.destination);
      continue;
    }
    o.held = false;
    o.checked_map = st.map_version;
    emit(st, EventType::order_resumed, -1, o.def.id, "reachable again", o.def.destination);
  }
}

void return_assigned(const ScenarioDef& sc, State& st, Drone& d, const std::string& reason) {
  if (d.order < 0 || st.orders[static_cast<std::size_t>(d.order)].state != OrderState::assigned) return;
  Order& o = st.orders[static_cast<std::size_t>(d.order)];
  bool unreachable = false;
  const std::optional<std::string> why = check_order(sc, st, o.def, &unreachable);
  if (!why && ++o.given_up <= 2) {
    o.state = OrderState::waiting;
    o.checked_map = st.map_version;
    emit(st, EventType::order_resumed, d.view.id, o.def.id, "back in the book: " + reason, d.view.position);
    return;
  }
  if (why) hold_or_reject(sc, st, o, d.view.id, "aborted: " + reason, unreachable, d.view.position);
  else reject(st, o, d.view.id, "aborted: " + reason, d.view.position);
}

// Orders are released through a queue by release time, so a long order
// list costs nothing per step; due orders go out in list order.
void queue_order(State& st, std::size_t order_index) { st.unreleased.emplace(st.orders[order_index].def.release, order_index); }

void release_orders(const ScenarioDef& sc, State& st) {
  std::vector<std::size_t> due;
  while (!st.unreleased.empty() && st.unreleased.begin()->first <= st.now) {
    due.push_back(st.unreleased.begin()->second);
    st.unreleased.erase(st.unreleased.begin());
  }
  std::sort(due.begin(), due.end());
  for (std::size_t i : due) {
    Order& o = st.orders[i];
    if (o.released) continue;
    o.released = true;
    o.m.id = o.def.id;
    ++st.counters.orders;
    emit(st, EventType::order_released, -1, o.def.id, "", o.def.destination);
    // An order accepted by submit() on this map is not planned again.
    if (o.checked_map == st.map_version) continue;
    bool unreachable = false;
    if (auto why = check_order(sc, st, o.def, &unreachable)) hold_or_reject(sc, st, o, -1, *why, unreachable, o.def.destination);
    else o.checked_map = st.map_version;
  }
}

double pad_hold_radius(const ScenarioDef& sc) { return 4 * (sc.drone.radius + sc.clearance) + sc.drone.radius + 2.0; }

void update_pads(const ScenarioDef& sc, State& st) {
  for (std::size_t b = 0; b < st.pad_owner.size(); ++b) {
    const int o = st.pad_owner[b];
    if (o < 0) continue;
    const Drone& d = st.drones[static_cast<std::size_t>(o)];
    const Phase ph = d.view.phase;
    const bool vertical = ph == Phase::takeoff || ph == Phase::land;
    // Near the pad in the plane, or climbing or descending right over it (a
    // drone changing layer there after takeoff, its body out of the plane):
    // a drone landing would go through its column.
    const double to_pad = (d.view.position - sc.bases[b].position).norm();
    const bool near_pad = (st.physics.drone_enabled(d.view.id) && to_pad < pad_hold_radius(sc)) ||
                          (sim::vertical(ph) && to_pad < 2 * sc.drone.radius + sc.clearance + 0.5);
    if (!(vertical || near_pad)) st.pad_owner[b] = -1;
  }
}

void dispatch(const ScenarioDef& sc, State& st) {
  std::vector<std::size_t> waiting;
  for (std::size_t i = 0; i < st.orders.size(); ++i)
    if (st.orders[i].released && st.orders[i].state == OrderState::waiting && !st.orders[i].held) waiting.push_back(i);
  std::stable_sort(waiting.begin(), waiting.end(), [&](std::size_t a, std::size_t b) {
    const OrderDef &x = st.orders[a].def, &y = st.orders[b].def;
    if (x.priority != y.priority) return x.priority > y.priority;
    if (x.release != y.release) return x.release < y.release;
    return x.id < y.id;
  });
  if (waiting.empty()) return;
  // A base launches one drone at a time: the next waits until the last one
  // (and anything else airborne) has cleared the pad. Landings go first: a
  // drone coming home burns its battery hovering, one on the ground does
  // not, so no drone leaves while one of the base's own is airborne on its
  // way home within the perception radius (on final approach, waiting for
  // the way in, or queueing for the pad).
  const double pad = 2 * (sc.drone.radius + sc.clearance) + sc.drone.radius;
  std::vector<char> pad_busy(sc.bases.size(), 0);
  std::vector<int> idle;
  for (const Drone& d : st.drones) {
    const Phase ph = d.view.phase;
    const auto b = static_cast<std::size_t>(d.view.base);
    if (ph == Phase::idle || ph == Phase::charging) idle.push_back(d.view.id);
    if (ph == Phase::takeoff || ph == Phase::land) pad_busy[b] = 1;  // launching or landing
    if (st.physics.drone_enabled(d.view.id) && !d.outbound && (d.view.position - sc.bases[b].position).norm() < sc.perception_radius)
      pad_busy[b] = 1;  // coming home, close by
  }
  if (idle.empty()) return;
  for (std::size_t b = 0; b < sc.bases.size(); ++b)
    for_each_drone_near(st, sc.bases[b].position, pad, [&](const Drone& d) {
      // Anything airborne over the pad, or going down to (or up from) a destination beside it.
      const bool there = st.physics.drone_enabled(d.view.id) || vertical(d.view.phase) || d.view.phase == Phase::deliver;
      if (there && (d.view.position - sc.bases[b].position).norm() < pad) pad_busy[b] = 1;
    });
  for (std::size_t oi : waiting) {
    Order& o = st.orders[oi];
    int best = -1;
    double best_d = 0;
    for (int id : idle) {
      Drone& d = st.drones[static_cast<std::size_t>(id)];
      if (d.view.phase != Phase::idle && d.view.phase != Phase::charging) continue;  // taken by an earlier order
      const auto b = static_cast<std::size_t>(d.view.base);
      if (pad_busy[b] || st.pad_owner[b] >= 0 || !st.base_open[b]) continue;
      const double dist = (o.def.destination - d.view.position).norm();
      const double need = round_trip_wh(sc, dist, o.def.payload) + sc.drone.reserve * sc.drone.battery_wh;
      if (d.view.battery_wh < need) continue;
      if (best < 0 || dist < best_d) { best = d.view.id; best_d = dist; }
    }
    if (best < 0) continue;
    Drone& d = st.drones[static_cast<std::size_t>(best)];
    o.state = OrderState::assigned;
    d.order = static_cast<int>(oi);
    d.view.order = o.def.id;
    d.view.payload = o.def.payload;
    st.physics.set_drone_mass(d.view.id, mass(sc, d));
    d.outbound = true;
    d.goal = o.def.destination;
    d.stops.clear();
    d.flown = 0;
    d.origin = d.view.position;
    d.trail.assign(1, d.view.position);
    d.forgotten_tries = 0;
    d.retrace = false;
    d.highest_layer = 0;
    d.replans = 0;
    d.energy_at_takeoff = d.view.battery_wh;
    emit(st, EventType::order_assigned, d.view.id, o.def.id, "", d.view.position);
    o.m.wait_s = st.now - o.def.release;
    o.takeoff_time = st.now;
    // Up from the pad to the lowest layer above it (on planes: to the approach altitude over it).
    const double ground = sc.bases[static_cast<std::size_t>(d.view.base)].altitude, up = cruise_altitude_over(sc, ground);
    d.layer = sc.layer_choice == LayerChoice::planes ? nearest_layer(sc, up) : layer_above(sc, ground);
    d.highest_layer = d.layer;
    start_vertical(st, d, Phase::takeoff, up);
    pad_busy[static_cast<std::size_t>(d.view.base)] = 1;
    st.pad_owner[static_cast<std::size_t>(d.view.base)] = d.view.id;
    emit(st, EventType::takeoff, d.view.id, o.def.id, "", d.view.position);
  }
}

void reject_assigned(State& st, Drone& d, const std::string& reason) {
  if (d.order < 0 || st.orders[static_cast<std::size_t>(d.order)].state != OrderState::assigned) return;
  Order& o = st.orders[static_cast<std::size_t>(d.order)];
  o.state = OrderState::rejected;
  o.m.rejected = true;
  o.m.reason = reason;
  ++st.counters.rejected;
  emit(st, EventType::order_rejected, d.view.id, o.def.id, reason, d.view.position);
}

void assign_chargers(const ScenarioDef& sc, State& st) {
  std::vector<int> used(sc.bases.size(), 0);
  for (Drone& d : st.drones) {
    if (d.view.phase != Phase::charging) d.on_charger = false;
    if (d.on_charger) ++used[static_cast<std::size_t>(d.view.base)];
  }
  for (Drone& d : st.drones) {
    const auto b = static_cast<std::size_t>(d.view.base);
    if (d.view.phase == Phase::charging && !d.on_charger && used[b] < sc.bases[b].chargers) {
      d.on_charger = true;
      ++used[b];
    }
  }
}

namespace {

// Drones of a closed base that are away go home to the nearest open base.
void rehome_from(const ScenarioDef& sc, State& st, std::size_t closed) {
  for (Drone& d : st.drones) {
    if (static_cast<std::size_t>(d.view.base) != closed) continue;
    const Phase ph = d.view.phase;
    if (ph == Phase::idle || ph == Phase::charging || ph == Phase::failed || ph == Phase::land) continue;
    int best = -1;
    for (std::size_t b = 0; b < sc.bases.size(); ++b)
      if (st.base_open[b] && (best < 0 || (sc.bases[b].position - d.view.position).norm() < (sc.bases[static_cast<std::size_t>(best)].position - d.view.position).norm()))
        best = static_cast<int>(b);
    if (best < 0) continue;  // every base closed: it keeps its own
    d.view.base = best;
    if (!d.outbound) d.goal = sc.bases[static_cast<std::size_t>(best)].position;
    emit(st, EventType::replanned, d.view.id, d.view.order, "home base closed: going to " + sc.bases[static_cast<std::size_t>(best)].name, d.view.position);
  }
}

}  // namespace

void apply_timed_events(const ScenarioDef& sc, State& st) {
  while (st.next_timed < st.timed_order.size() && sc.events[st.timed_order[st.next_timed]].time <= st.now) {
    const TimedEventDef& e = sc.events[st.timed_order[st.next_timed++]];
    switch (e.kind) {
      case TimedEventKind::add_obstacle:
      case TimedEventKind::remove_obstacle:
        change_area(sc, st, e.polygon, e.kind == TimedEventKind::add_obstacle, "");
        break;
      case TimedEventKind::add_order: {
        Order o(e.order);
        o.def.release = std::max(o.def.release, st.now);
        st.orders.push_back(o);
        queue_order(st, st.orders.size() - 1);
        break;
      }
      case TimedEventKind::close_base:
      case TimedEventKind::open_base: {
        const auto b = static_cast<std::size_t>(e.base);
        st.base_open[b] = e.kind == TimedEventKind::open_base;
        emit(st, st.base_open[b] ? EventType::base_opened : EventType::base_closed, -1, "", sc.bases[b].name, sc.bases[b].position);
        if (!st.base_open[b]) rehome_from(sc, st, b);
        break;
      }
      case TimedEventKind::fail_drone:
        if (e.drone >= 0 && static_cast<std::size_t>(e.drone) < st.drones.size() && st.drones[static_cast<std::size_t>(e.drone)].view.phase != Phase::failed) {
          fail(st, st.drones[static_cast<std::size_t>(e.drone)], "failed by a scenario event");
          ++st.counters.injected_failures;
        }
        break;
    }
  }
}

}  // namespace autodrone::sim
