// The world: Box2D bodies for obstacles and drones, the drones' missions, the
// dispatcher, and the event log. Box2D stays inside this file.
#include "autodrone/sim/world.hpp"

#include "autodrone/planner/planner.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <random>

namespace autodrone::sim {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::idle: return "idle";
    case Phase::charging: return "charging";
    case Phase::takeoff: return "takeoff";
    case Phase::perceive: return "perceive";
    case Phase::cruise: return "cruise";
    case Phase::descend: return "descend";
    case Phase::deliver: return "deliver";
    case Phase::climb: return "climb";
    case Phase::land: return "land";
    case Phase::failed: return "failed";
  }
  return "?";
}

const char* to_string(EventType t) {
  switch (t) {
    case EventType::order_released: return "order_released";
    case EventType::order_assigned: return "order_assigned";
    case EventType::order_rejected: return "order_rejected";
    case EventType::takeoff: return "takeoff";
    case EventType::stop_reached: return "stop_reached";
    case EventType::replanned: return "replanned";
    case EventType::altitude_changed: return "altitude_changed";
    case EventType::delivered: return "delivered";
    case EventType::returned: return "returned";
    case EventType::charged: return "charged";
    case EventType::separation_lost: return "separation_lost";
    case EventType::collision: return "collision";
    case EventType::failure: return "failure";
    case EventType::obstacle_added: return "obstacle_added";
    case EventType::obstacle_removed: return "obstacle_removed";
    case EventType::base_closed: return "base_closed";
    case EventType::base_opened: return "base_opened";
    case EventType::phase_changed: return "phase_changed";
  }
  return "?";
}

namespace {

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') { out += '\\'; out += c; }
    else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); out += b; }
    else out += c;
  }
  return out;
}

}  // namespace

std::string to_json_line(const Event& e) {
  char head[160];
  std::snprintf(head, sizeof head, "{\"t\":%.3f,\"type\":\"%s\",\"drone\":%d,\"x\":%.3f,\"y\":%.3f", e.time, to_string(e.type), e.drone,
                e.where.x(), e.where.y());
  std::string s = head;
  if (!e.order.empty()) s += ",\"order\":\"" + json_escape(e.order) + "\"";
  if (!e.detail.empty()) s += ",\"detail\":\"" + json_escape(e.detail) + "\"";
  s += "}";
  return s;
}

namespace {

constexpr double kGravity = 9.81;
constexpr std::uint16_t kDroneBit0 = 1u << 8;  // drones on layer k: bit 8 + k
constexpr int kMaxWaits = 30;                  // then take the way round
constexpr double kColumnLookahead = 600.0;      // s: how far ahead a drone looks for a gap over its destination
constexpr double kDeliverSeconds = 2.0;         // at the destination, on the ground
constexpr double kMaxHoldSeconds = 3.0;         // stopped giving way this long: step aside

// Hover power of a multirotor carrying `mass_kg` in all (Dorling et al. 2017,
// "Vehicle Routing Problems for Drone Delivery", eq. 4): P = m^1.5 sqrt(g^3 /
// (2 rho zeta h)), air density rho = 1.204 kg/m^3, h = 6 rotors with
// zeta = 0.0064 m^2 of blade disc each (their DJI S900 example). Cruise is
// taken at hover power, as in their model; climbing adds m g v / eta, eta = 0.7.
double hover_power_w(double mass_kg) {
  constexpr double rho = 1.204, zeta = 0.0064, rotors = 6;
  return mass_kg * std::sqrt(mass_kg) * std::sqrt(kGravity * kGravity * kGravity / (2 * rho * zeta * rotors));
}
double climb_power_w(double mass_kg, double rate) { return hover_power_w(mass_kg) + mass_kg * kGravity * rate / 0.7; }

// Deterministic uniform doubles in [0, 1) from a 64-bit stream (the standard
// distributions are implementation-defined, the engine is not).
struct Random {
  std::mt19937_64 engine;
  explicit Random(std::uint64_t seed) : engine(seed) {}
  double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
};

enum class OrderState { waiting, assigned, delivered, rejected };

struct Order {
  explicit Order(OrderDef d) : def(std::move(d)) {}
  OrderDef def;
  OrderState state = OrderState::waiting;
  bool released = false;
  OrderMetrics m;
  double takeoff_time = 0;
};

struct Drone {
  DroneView view;
  b2Body* body = nullptr;
  int layer = 0;
  double phase_until = 0;          // end of a timed phase (takeoff, perceive, ...)
  int order = -1;                  // index into orders
  bool outbound = false;           // flying to the destination (else home)
  Vec2 goal{0, 0};
  std::vector<Vec2> legs;          // current polyline, world metres
  std::size_t leg = 0;             // index of the waypoint being flown to
  bool final_leg = false;          // the polyline ends at the goal
  std::vector<Vec2> stops;         // stops of this journey
  double flown = 0;                // metres flown on this journey
  int replans = 0;
  int waits = 0;                   // consecutive waits for a moving obstacle
  std::vector<std::unique_ptr<planner::Planner>> memory;  // what it has perceived, per layer
  bool on_charger = false;
  bool evading = false;  // flying an escape leg: not braked by the in-flight check
  bool over_base = false;  // airborne near a base this step (set with the spatial hash)
  Vec2 return_from{0, 0};  // where the way home began
  Vec2 origin{0, 0};       // where the outbound journey began (its base)
  double speed_cap = std::numeric_limits<double>::infinity();  // m/s, set by traffic (see give_way)
  double held_since = -1;  // when giving way stopped it (-1: not stopped)
  double evade_retry_at = 0;  // a failed escape search is not repeated before this time
  double last_ahead = -1;     // when the in-flight check last stopped it
  bool holding_for_pad = false;  // hovering near its base until the pad is free
  int ahead_streak = 0;       // in-flight stops in quick succession
  // What remember() last saw, to skip looking again from the same place.
  bool remembered = false;
  Vec2 remembered_at{0, 0};
  std::uint64_t remembered_version = 0;
  std::vector<int> remembered_counts;
  double energy_at_takeoff = 0;
  double busy_time = 0;
  double plan_us = 0;               // planner wall time spent making the current leg
  std::uint64_t plan_version = 0;   // increments whenever the leg changes
};

struct Moving {
  explicit Moving(MovingObstacleDef d) : def(std::move(d)) {}
  MovingObstacleDef def;
  b2Body* body = nullptr;
  std::size_t next = 1;
  int direction = 1;
  Vec2 pos{0, 0};
  Vec2 vel{0, 0};  // current velocity, as a tracker would see it
};

class Contacts : public b2ContactListener {
 public:
  std::vector<std::pair<int, int>> begun;  // (drone, other drone or -1)
  void BeginContact(b2Contact* c) override {
    const auto a = c->GetFixtureA()->GetBody()->GetUserData().pointer, b = c->GetFixtureB()->GetBody()->GetUserData().pointer;
    // user data: drone id + 1, or 0 for obstacles
    if (a == 0 && b == 0) return;
    if (a && b) begun.emplace_back(static_cast<int>(a) - 1, static_cast<int>(b) - 1);
    else begun.emplace_back(static_cast<int>(a ? a : b) - 1, -1);
  }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

struct World::Impl {
  ScenarioDef sc;
  planner::Grid truth;     // static obstacles now (timed events change it)
  double dt = 0.02;
  double now = 0;
  std::uint64_t step_count = 0;
  Random rng;
  b2World world{b2Vec2(0, 0)};
  Contacts contacts;
  std::vector<b2Body*> statics;
  std::vector<Moving> moving;
  std::vector<Drone> drones;
  std::vector<DroneView> views;
  std::vector<Order> orders;
  std::vector<Event> events;
  std::vector<std::size_t> timed_order;  // scenario events sorted by time
  std::size_t next_timed = 0;
  int collisions = 0, separation_losses = 0, failures = 0, injected_failures = 0;
  std::vector<std::pair<int, int>> separated;  // pairs currently too close, sorted
  std::vector<int> layer_choices = std::vector<int>(sc.layers.size(), 0);
  // Each base's pad is held by one drone at a time: from takeoff until it has
  // left the pad's surroundings, and from its final approach until it lands.
  std::vector<int> pad_owner = std::vector<int>(sc.bases.size(), -1);
  std::vector<char> base_open = std::vector<char>(sc.bases.size(), 1);  // legs planned on each layer
  std::multimap<double, std::size_t> unreleased;  // (release time, order index)
  std::vector<Event> between_steps;  // events of calls made between steps
  std::vector<std::pair<planner::Polygon, std::string>> deferred;  // obstacles waiting for drones to move on
  std::vector<double> planner_us;
  double plan_clock_us = 0;  // all planner wall time so far
  std::vector<planner::Polygon> static_rects;  // the merged rectangles of build_statics
  std::uint64_t map_version = 0;  // increments when the static map changes
  std::map<int, std::unique_ptr<planner::Planner>> global;  // full-knowledge planner per layer
  int refine = 1;  // perception and planning at the map's precision / refine
  std::vector<std::unique_ptr<planner::Planner>> fleet_memory;  // memory: fleet
  // Airborne drones by cell of a uniform grid, rebuilt every step, for the
  // queries that would otherwise look at every pair.
  double hash_cell = 50;
  int hash_cols = 1, hash_rows = 1;
  std::vector<int> hash_start;  // per cell: first index into hash_ids (counting sort)
  std::vector<int> hash_ids;    // active drones, grouped by cell
  std::vector<int> hash_cell_of;
  void rebuild_hash() {
    const std::size_t cells = static_cast<std::size_t>(hash_cols) * static_cast<std::size_t>(hash_rows);
    hash_start.assign(cells + 1, 0);
    hash_cell_of.assign(drones.size(), -1);
    for (const Drone& d : drones)
      if (d.view.phase != Phase::idle && d.view.phase != Phase::charging && d.view.phase != Phase::failed) {
        const int k = cell_of(d.view.position);
        hash_cell_of[static_cast<std::size_t>(d.view.id)] = k;
        ++hash_start[static_cast<std::size_t>(k) + 1];
      }
    for (std::size_t i = 0; i < cells; ++i) hash_start[i + 1] += hash_start[i];
    hash_ids.assign(static_cast<std::size_t>(hash_start[cells]), 0);
    std::vector<int> fill(hash_start.begin(), hash_start.end() - 1);
    for (std::size_t id = 0; id < drones.size(); ++id)
      if (hash_cell_of[id] >= 0) hash_ids[static_cast<std::size_t>(fill[static_cast<std::size_t>(hash_cell_of[id])]++)] = static_cast<int>(id);
    // Which airborne drones are over a base: they hold the column there.
    const double over = 3 * (2 * (sc.drone.radius + sc.clearance) + sc.drone.radius);
    for (Drone& d : drones) d.over_base = false;
    for (const BaseDef& b : sc.bases)
      near(b.position, over, [&](const Drone& d) {
        if ((d.view.position - b.position).norm() < over) drones[static_cast<std::size_t>(d.view.id)].over_base = true;
      });
  }
  int cell_of(const Vec2& p) const {
    const int cx = std::clamp(static_cast<int>(std::floor(p.x() / hash_cell)), 0, hash_cols - 1);
    const int cy = std::clamp(static_cast<int>(std::floor(p.y() / hash_cell)), 0, hash_rows - 1);
    return cy * hash_cols + cx;
  }
  // Calls f(drone) for the active drones that may lie within r of p.
  template <class F>
  void near(const Vec2& p, double r, F&& f) const {
    const int x0 = std::max(0, static_cast<int>(std::floor((p.x() - r) / hash_cell))), x1 = std::min(hash_cols - 1, static_cast<int>(std::floor((p.x() + r) / hash_cell)));
    const int y0 = std::max(0, static_cast<int>(std::floor((p.y() - r) / hash_cell))), y1 = std::min(hash_rows - 1, static_cast<int>(std::floor((p.y() + r) / hash_cell)));
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) {
        const std::size_t k = static_cast<std::size_t>(cy * hash_cols + cx);
        for (int i = hash_start[k]; i < hash_start[k + 1]; ++i) f(drones[static_cast<std::size_t>(hash_ids[static_cast<std::size_t>(i)])]);
      }
  }

  explicit Impl(const ScenarioDef& s) : sc(s), truth(s.map), dt(1.0 / s.step_hz), rng(s.seed) {
    // Conservative inflation blocks whole cells, so a clearance needs cells
    // finer than the corridors it must fit through.
    if (sc.perception_cell > 0) refine = static_cast<int>(std::lround(truth.cell_size() / sc.perception_cell));
    else refine = std::clamp(static_cast<int>(std::ceil(truth.cell_size() / (sc.drone.radius + sc.clearance) - 1e-9)), 1, 4);
    world.SetContactListener(&contacts);
    // A drone moves at most cruise / step_hz per step (0.24 m at 12 m/s and 50 Hz),
    // less than its radius, against obstacles at least a cell wide: it cannot
    // tunnel, so continuous collision would only cost time.
    world.SetContinuousPhysics(sc.drone.cruise_speed / sc.step_hz >= sc.drone.radius);
    hash_cols = static_cast<int>(std::ceil(truth.width_m() / hash_cell)) + 1;
    hash_rows = static_cast<int>(std::ceil(truth.height_m() / hash_cell)) + 1;
    build_statics();
    for (const MovingObstacleDef& m : sc.moving) add_moving(m);
    int id = 0;
    for (std::size_t b = 0; b < sc.bases.size(); ++b)
      for (int k = 0; k < sc.bases[b].drones; ++k) add_drone(id++, static_cast<int>(b));
    for (const OrderDef& o : sc.orders) orders.emplace_back(o);
    generate_orders();
    std::stable_sort(orders.begin(), orders.end(), [](const Order& a, const Order& b) { return a.def.release < b.def.release; });
    for (std::size_t i = 0; i < orders.size(); ++i) queue_order(i);
    for (std::size_t i = 0; i < sc.events.size(); ++i) timed_order.push_back(i);
    std::stable_sort(timed_order.begin(), timed_order.end(), [&](std::size_t a, std::size_t b) { return sc.events[a].time < sc.events[b].time; });
    views.resize(drones.size());
  }

  std::map<std::string, int> replans_by_reason;
  std::vector<JourneyMetrics> journeys;
  void emit(EventType t, int drone, const std::string& order, const std::string& detail, Vec2 where) {
    if (t == EventType::replanned) ++replans_by_reason[detail];
    events.push_back({now, t, drone, order, detail, where});
  }

  // Layers an obstacle of this height blocks, as collision category bits.
  std::uint16_t layer_bits(double height) const {
    std::uint16_t bits = 0;
    for (std::size_t k = 0; k < sc.layers.size(); ++k)
      if (height > sc.layers[k]) bits = static_cast<std::uint16_t>(bits | (1u << k));
    return bits;
  }

  // Static obstacles as few rectangles: runs of equal-layer cells in a row,
  // merged with identical runs in the rows above.
  void build_statics() {
    for (b2Body* b : statics) world.DestroyBody(b);
    statics.clear();
    static_rects.clear();
    const int W = truth.width(), H = truth.height();
    const double p = truth.cell_size();
    std::vector<char> used(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0);
    auto bits_at = [&](int x, int y) { return truth.blocked(x, y) ? layer_bits(truth.obstacle_height(x, y)) : std::uint16_t{0}; };
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const std::uint16_t bits = bits_at(x, y);
        if (!truth.blocked(x, y) || used[static_cast<std::size_t>(y) * W + x]) continue;
        int x1 = x;
        while (x1 + 1 < W && truth.blocked(x1 + 1, y) && !used[static_cast<std::size_t>(y) * W + x1 + 1] && bits_at(x1 + 1, y) == bits) ++x1;
        int y1 = y;
        for (;;) {
          if (y1 + 1 >= H) break;
          bool same = true;
          for (int k = x; k <= x1 && same; ++k)
            same = truth.blocked(k, y1 + 1) && !used[static_cast<std::size_t>(y1 + 1) * W + k] && bits_at(k, y1 + 1) == bits;
          if (!same) break;
          ++y1;
        }
        double tallest = 0;
        for (int yy = y; yy <= y1; ++yy)
          for (int xx = x; xx <= x1; ++xx) {
            used[static_cast<std::size_t>(yy) * W + xx] = 1;
            tallest = std::max(tallest, truth.obstacle_height(xx, yy));
          }
        static_rects.push_back({{Vec2(x * p, y * p), Vec2((x1 + 1) * p, y * p), Vec2((x1 + 1) * p, (y1 + 1) * p), Vec2(x * p, (y1 + 1) * p)}, tallest});
        if (bits == 0) continue;  // below every layer: nothing to hit
        b2BodyDef def;
        def.type = b2_staticBody;
        b2Body* body = world.CreateBody(&def);
        b2PolygonShape box;
        const float hw = static_cast<float>((x1 - x + 1) * p / 2), hh = static_cast<float>((y1 - y + 1) * p / 2);
        box.SetAsBox(hw, hh, b2Vec2(static_cast<float>(x * p) + hw, static_cast<float>(y * p) + hh), 0);
        b2FixtureDef fd;
        fd.shape = &box;
        fd.filter.categoryBits = bits;
        fd.filter.maskBits = 0xFF00;
        body->CreateFixture(&fd);
        statics.push_back(body);
      }
  }

  void add_moving(const MovingObstacleDef& m) {
    Moving mv(m);
    mv.pos = m.route[0];
    b2BodyDef def;
    def.type = b2_kinematicBody;
    def.position.Set(static_cast<float>(mv.pos.x()), static_cast<float>(mv.pos.y()));
    mv.body = world.CreateBody(&def);
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(m.width / 2), static_cast<float>(m.depth / 2));
    b2FixtureDef fd;
    fd.shape = &box;
    fd.filter.categoryBits = layer_bits(m.height);
    fd.filter.maskBits = 0xFF00;
    mv.body->CreateFixture(&fd);
    moving.push_back(mv);
  }

  void add_drone(int id, int base) {
    Drone d;
    d.view.id = id;
    d.view.base = base;
    d.view.position = sc.bases[static_cast<std::size_t>(base)].position;
    d.view.battery_wh = sc.drone.battery_wh;
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(static_cast<float>(d.view.position.x()), static_cast<float>(d.view.position.y()));
    def.fixedRotation = true;
    def.enabled = false;  // parked
    def.userData.pointer = static_cast<std::uintptr_t>(id + 1);
    d.body = world.CreateBody(&def);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(sc.drone.radius);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = static_cast<float>(sc.drone.empty_mass / (std::numbers::pi * sc.drone.radius * sc.drone.radius));
    fd.filter.categoryBits = kDroneBit0;
    fd.filter.maskBits = static_cast<std::uint16_t>(kDroneBit0 | 1u);
    d.body->CreateFixture(&fd);
    drones.push_back(std::move(d));
  }

  // The body's mass is the drone's and its payload's.
  void set_mass(Drone& d) {
    b2MassData md;
    d.body->GetMassData(&md);
    md.I *= static_cast<float>(mass(d)) / std::max(md.mass, 1e-6f);
    md.mass = static_cast<float>(mass(d));
    d.body->SetMassData(&md);
  }

  void set_layer(Drone& d, int layer) {
    d.layer = layer;
    d.view.altitude = sc.layers[static_cast<std::size_t>(layer)];
    b2Filter f;
    f.categoryBits = static_cast<std::uint16_t>(kDroneBit0 << layer);
    f.maskBits = static_cast<std::uint16_t>((kDroneBit0 << layer) | (1u << layer));
    d.body->GetFixtureList()->SetFilterData(f);
  }

  // Free at ground level: a destination must not lie in any obstacle.
  bool ground_free(const Vec2& p) const {
    const double c = truth.cell_size();
    const int x = std::min(static_cast<int>(p.x() / c), truth.width() - 1), y = std::min(static_cast<int>(p.y() / c), truth.height() - 1);
    return !truth.blocked(x, y);
  }

  // p is at least r metres from every blocked cell and from the map's edge.
  bool clear_of_obstacles(const Vec2& p, double r) const {
    if (p.x() < r || p.y() < r || p.x() > truth.width_m() - r || p.y() > truth.height_m() - r) return false;
    const double c = truth.cell_size();
    const int x0 = static_cast<int>(std::floor((p.x() - r) / c)), x1 = static_cast<int>(std::floor((p.x() + r) / c));
    const int y0 = static_cast<int>(std::floor((p.y() - r) / c)), y1 = static_cast<int>(std::floor((p.y() + r) / c));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (!truth.blocked(x, y)) continue;
        const double dx = std::max({x * c - p.x(), 0.0, p.x() - (x + 1) * c}), dy = std::max({y * c - p.y(), 0.0, p.y() - (y + 1) * c});
        if (dx * dx + dy * dy < r * r) return false;
      }
    return true;
  }

  // Destinations are uniform over the points a drone can hover over: free,
  // and at least its radius plus the clearance from every obstacle.
  void generate_orders() {
    const OrderStreamDef& g = sc.order_stream;
    double t = g.start;
    for (int i = 0; i < g.count; ++i) {
      t += -std::log(1 - rng.uniform()) * 3600.0 / g.rate_per_hour;
      Vec2 dest;
      for (int tries = 0; tries < 1000; ++tries) {
        dest = {rng.uniform() * truth.width_m(), rng.uniform() * truth.height_m()};
        // One planning cell more than the clearance: planning inflates whole cells.
        if (ground_free(dest) && clear_of_obstacles(dest, sc.drone.radius + sc.clearance + truth.cell_size() / refine)) break;
      }
      OrderDef o;
      char id[32];
      std::snprintf(id, sizeof id, "gen-%05d", i);
      o.id = id;
      o.destination = dest;
      o.payload = g.payload_min + (g.payload_max - g.payload_min) * rng.uniform();
      o.release = t;
      if (g.deadline_after) o.deadline = t + *g.deadline_after;
      orders.emplace_back(o);
    }
  }

  planner::Planner& global_planner(int layer) {
    auto& p = global[layer];
    if (!p) {
      planner::PlannerDef def;
      def.clearance_m = sc.drone.radius + sc.clearance;
      p = std::make_unique<planner::Planner>(truth.at_altitude(sc.layers[static_cast<std::size_t>(layer)]).refined(refine), def);
    }
    return *p;
  }

  double mass(const Drone& d) const { return sc.drone.empty_mass + d.view.payload; }

  // Energy (Wh) to fly `distance` m at total mass `m` kg, stops included: one
  // about every 0.8 perception radii, each costing the perception time and
  // the time lost braking to a hover and accelerating again (v / a).
  double flight_wh(double distance, double m) const {
    const double v = sc.drone.cruise_speed;
    const double stops = distance / (0.8 * sc.perception_radius);
    return hover_power_w(m) * (distance / v + stops * (sc.perception_time + v / sc.drone.acceleration)) / 3600;
  }

  // Energy in Wh for a round trip of `distance_m` each way (straight line) with
  // `payload` out: the way lengthened by 1.4 for obstacles, stops, climbs and
  // descents, plus 10 % and 5 % of capacity for what the estimate misses.
  double round_trip_wh(double distance_m, double payload) const {
    const double detour = 1.4, alt = sc.layers.back();
    const double loaded = sc.drone.empty_mass + payload, empty = sc.drone.empty_mass;
    const double t_climb = alt / sc.drone.climb_rate, t_descent = alt / sc.drone.descent_rate;
    const double wh = flight_wh(detour * distance_m, loaded) + flight_wh(detour * distance_m, empty) +
                      (climb_power_w(loaded, sc.drone.climb_rate) * t_climb + climb_power_w(empty, sc.drone.climb_rate) * t_climb +
                       hover_power_w(loaded) * (t_descent + 2.0) + hover_power_w(empty) * t_descent) / 3600.0;
    return wh * 1.1 + 0.05 * sc.drone.battery_wh;
  }

  // Checks an order as the dispatcher will; returns the reason for rejection.
  std::optional<std::string> reject_reason(const OrderDef& o) {
    if (!std::isfinite(o.destination.x()) || !std::isfinite(o.destination.y())) return "destination is not a finite point";
    if (o.destination.x() < 0 || o.destination.y() < 0 || o.destination.x() > truth.width_m() || o.destination.y() > truth.height_m())
      return "destination is outside the map";
    if (!ground_free(o.destination)) return "destination is inside an obstacle";
    if (!(o.payload >= 0)) return "payload must be >= 0";
    if (o.payload > sc.drone.max_payload) return "payload " + std::to_string(o.payload) + " kg exceeds the drones' maximum " + std::to_string(sc.drone.max_payload) + " kg";
    const double usable = sc.drone.battery_wh * (1 - sc.drone.reserve);
    bool in_range = false, reachable = false;
    planner::Planner& top = global_planner(static_cast<int>(sc.layers.size()) - 1);
    for (const BaseDef& b : sc.bases) {
      if (b.drones == 0) continue;
      if (round_trip_wh((o.destination - b.position).norm(), o.payload) > usable) continue;
      in_range = true;
      auto t0 = std::chrono::steady_clock::now();
      const planner::PlanResult r = top.plan(b.position, o.destination);
      planner_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      if (r.found()) { reachable = true; break; }
      if (r.status == planner::Status::invalid_endpoint) return "no drone can hover there: " + r.reason;
    }
    if (!in_range) return "beyond every drone's range from its base";
    if (!reachable) return "unreachable from every base in range";
    return std::nullopt;
  }

  // Orders are released through a queue by release time, so a long order
  // list costs nothing per step; due orders go out in list order, as before.
  void queue_order(std::size_t i) { unreleased.emplace(orders[i].def.release, i); }
  void release_orders() {
    std::vector<std::size_t> due;
    while (!unreleased.empty() && unreleased.begin()->first <= now) {
      due.push_back(unreleased.begin()->second);
      unreleased.erase(unreleased.begin());
    }
    std::sort(due.begin(), due.end());
    for (std::size_t i : due) {
      Order& o = orders[i];
      if (o.released) continue;
      o.released = true;
      o.m.id = o.def.id;
      emit(EventType::order_released, -1, o.def.id, "", o.def.destination);
      if (auto why = reject_reason(o.def)) {
        o.state = OrderState::rejected;
        o.m.rejected = true;
        o.m.reason = *why;
        emit(EventType::order_rejected, -1, o.def.id, *why, o.def.destination);
      }
    }
  }

  // The surroundings of a pad: a drone arriving there waits for the pad.
  double pad_hold_radius() const { return 4 * (sc.drone.radius + sc.clearance) + sc.drone.radius + 2.0; }
  // Frees pads whose holder has landed, gone, or failed.
  void update_pads() {
    for (std::size_t b = 0; b < pad_owner.size(); ++b) {
      const int o = pad_owner[b];
      if (o < 0) continue;
      const Drone& d = drones[static_cast<std::size_t>(o)];
      const Phase ph = d.view.phase;
      const bool vertical = ph == Phase::takeoff || ph == Phase::land;
      const bool near_pad = d.body->IsEnabled() && (d.view.position - sc.bases[b].position).norm() < pad_hold_radius();
      if (!(vertical || near_pad)) pad_owner[b] = -1;
    }
  }

  // Nearest feasible idle drone first; orders by priority, then release, then id.
  void dispatch() {
    std::vector<std::size_t> waiting;
    for (std::size_t i = 0; i < orders.size(); ++i)
      if (orders[i].released && orders[i].state == OrderState::waiting) waiting.push_back(i);
    std::stable_sort(waiting.begin(), waiting.end(), [&](std::size_t a, std::size_t b) {
      const OrderDef &x = orders[a].def, &y = orders[b].def;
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
    for (const Drone& d : drones) {
      const Phase ph = d.view.phase;
      const auto b = static_cast<std::size_t>(d.view.base);
      if (ph == Phase::idle || ph == Phase::charging) idle.push_back(d.view.id);
      if (ph == Phase::takeoff || ph == Phase::land) pad_busy[b] = 1;  // launching or landing
      if (d.body->IsEnabled() && !d.outbound && (d.view.position - sc.bases[b].position).norm() < sc.perception_radius)
        pad_busy[b] = 1;  // coming home, close by
    }
    if (idle.empty()) return;
    for (std::size_t b = 0; b < sc.bases.size(); ++b)
      near(sc.bases[b].position, pad, [&](const Drone& d) {
        if (d.body->IsEnabled() && (d.view.position - sc.bases[b].position).norm() < pad) pad_busy[b] = 1;
      });
    for (std::size_t oi : waiting) {
      Order& o = orders[oi];
      int best = -1;
      double best_d = 0;
      for (int id : idle) {
        Drone& d = drones[static_cast<std::size_t>(id)];
        if (d.view.phase != Phase::idle && d.view.phase != Phase::charging) continue;  // taken by an earlier order
        if (pad_busy[static_cast<std::size_t>(d.view.base)] || pad_owner[static_cast<std::size_t>(d.view.base)] >= 0 ||
            !base_open[static_cast<std::size_t>(d.view.base)])
          continue;
        const double dist = (o.def.destination - d.view.position).norm();
        const double need = round_trip_wh(dist, o.def.payload) + sc.drone.reserve * sc.drone.battery_wh;
        if (d.view.battery_wh < need) continue;
        if (best < 0 || dist < best_d) { best = d.view.id; best_d = dist; }
      }
      if (best < 0) continue;
      Drone& d = drones[static_cast<std::size_t>(best)];
      o.state = OrderState::assigned;
      d.order = static_cast<int>(oi);
      d.view.order = o.def.id;
      d.view.payload = o.def.payload;
      set_mass(d);
      d.outbound = true;
      d.goal = o.def.destination;
      d.stops.clear();
      d.flown = 0;
      d.origin = d.view.position;
      d.replans = 0;
      d.energy_at_takeoff = d.view.battery_wh;
      emit(EventType::order_assigned, d.view.id, o.def.id, "", d.view.position);
      o.m.wait_s = now - o.def.release;
      o.takeoff_time = now;
      start_phase(d, Phase::takeoff, sc.layers[0] / sc.drone.climb_rate);
      pad_busy[static_cast<std::size_t>(d.view.base)] = 1;
      pad_owner[static_cast<std::size_t>(d.view.base)] = d.view.id;
      emit(EventType::takeoff, d.view.id, o.def.id, "", d.view.position);
    }
  }

  void start_phase(Drone& d, Phase p, double duration) {
    if (d.view.phase != p)
      emit(EventType::phase_changed, d.view.id, d.view.order, std::string(to_string(d.view.phase)) + " -> " + to_string(p), d.view.position);
    d.view.phase = p;
    d.phase_until = now + duration;
    const bool flying = p == Phase::cruise || p == Phase::perceive;
    if (d.body->IsEnabled() != flying) d.body->SetEnabled(flying);
    if (!flying) d.body->SetLinearVelocity(b2Vec2(0, 0));
  }

  void fail(Drone& d, const std::string& why) {
    emit(EventType::failure, d.view.id, d.view.order, why, d.view.position);
    ++failures;
    reject_assigned(d, "drone failed: " + why);
    d.order = -1;
    start_phase(d, Phase::failed, 0);
    d.body->SetEnabled(false);
  }

  // Everything that moves and that a drone at `altitude` could meet: moving
  // obstacles taller than it, and the other airborne drones on its layer.
  struct Mover {
    Vec2 pos, vel;
    double hx, hy;   // half extents, m
    double speed;    // m/s, for the growing margin
    const Drone* drone = nullptr;    // the drone it is, if it is one
    const Moving* moving = nullptr;  // the moving obstacle it is, if it is one
  };
  // Where a mover will be after t seconds: a drone along its shared leg, a
  // moving obstacle along its published route.
  Vec2 mover_position_after(const Mover& m, double t) const {
    if (m.drone) return drone_position_after(*m.drone, t);
    if (m.moving) return route_position_after(*m.moving, t);
    return m.pos + m.vel * t;
  }
  // The result is a buffer reused by the next call: copy it to keep it across one.
  // include_close: also the drones already closer than twice the clearance
  // radius (left out for planning, which could not start otherwise).
  const std::vector<Mover>& movers_for(const Drone& self, double altitude, double range, bool include_close = false) const {
    thread_local std::vector<Mover> out;  // reused: called several times a step per drone
    out.clear();
    for (const Moving& m : moving)
      if (m.def.height > altitude) out.push_back({m.pos, m.vel, m.def.width / 2, m.def.depth / 2, m.def.speed, nullptr, &m});
    near(self.view.position, range, [&](const Drone& o) {
      if (o.view.id == self.view.id) return;
      if (!include_close && (o.view.position - self.view.position).norm() <= 2 * (sc.drone.radius + sc.clearance)) return;
      // A drone climbing or descending holds its column at every altitude, and
      // so does the one in the air over a base that holds its pad: it is about
      // to go through them all. (Drones waiting for the pad are only hovering:
      // were they columns, the pad's holder could never reach it.)
      const Phase ph = o.view.phase;
      const bool vertical = ph == Phase::takeoff || ph == Phase::land || ph == Phase::descend || ph == Phase::deliver || ph == Phase::climb ||
                            (o.body->IsEnabled() && o.over_base && pad_owner[static_cast<std::size_t>(o.view.base)] == o.view.id);
      if ((o.body->IsEnabled() && o.view.altitude == altitude) || vertical)
        out.push_back({o.view.position, o.view.velocity, sc.drone.radius, sc.drone.radius, o.view.velocity.norm(), &o});
    });
    return out;
  }

  // The cells of the perception window around c, at the planning precision:
  // the square around the disc of the perception radius, clipped to the map.
  struct WindowCells {
    int k;           // refinement of the map's cells
    double p;        // cell size, m
    int x0, y0, x1, y1;
  };
  // The cells of row y whose centres lie within the perception radius of c:
  // [lo, hi] (empty if lo > hi), within the window's columns.
  std::pair<int, int> disc_row(const WindowCells& wc, const Vec2& c, int y) const {
    const double R = sc.perception_radius, dy = (y + 0.5) * wc.p - c.y();
    if (std::abs(dy) > R) return {1, 0};
    const double half = std::sqrt(R * R - dy * dy);
    return {std::max(wc.x0, static_cast<int>(std::ceil((c.x() - half) / wc.p - 0.5))),
            std::min(wc.x1, static_cast<int>(std::floor((c.x() + half) / wc.p - 0.5)))};
  }
  WindowCells window_cells(const Vec2& c) const {
    const int k = refine;
    const double p = truth.cell_size() / k, R = sc.perception_radius;
    return {k, p, std::max(0, static_cast<int>(std::floor((c.x() - R) / p))), std::max(0, static_cast<int>(std::floor((c.y() - R) / p))),
            std::min(truth.width() * k - 1, static_cast<int>(std::floor((c.x() + R) / p))),
            std::min(truth.height() * k - 1, static_cast<int>(std::floor((c.y() + R) / p)))};
  }

  // The window a drone perceives at a stop, as a grid in its own frame: cells
  // farther than the perception radius are unknown and so treated as blocked;
  // static obstacles taller than the altitude and moving obstacles where they
  // are now, grown by how far they can move during the next leg, are blocked.
  struct Window {
    planner::Grid grid;
    Vec2 origin{0, 0};  // world position of the window grid's (0, 0)
    int blocked = 0;    // perceived obstacle cells (for the layer heuristic)
  };
  Window perceive(const Drone& d, double altitude, bool with_moving = true) const {
    const WindowCells wc = window_cells(d.view.position);
    const int k = wc.k, x0 = wc.x0, y0 = wc.y0, x1 = wc.x1, y1 = wc.y1;
    const double p = wc.p, R = sc.perception_radius;
    const Vec2 c = d.view.position;
    Window w{planner::Grid(x1 - x0 + 1, y1 - y0 + 1, p), {x0 * p, y0 * p}, 0};
    // Drones farther than the radius plus how far they fly in the look-ahead cannot matter.
    const double range = R + sc.drone.cruise_speed * (1.5 * R / sc.drone.cruise_speed + 2.0);
    static const std::vector<Mover> none;
    const std::vector<Mover>& movers = with_moving ? movers_for(d, altitude, range) : none;
    for (int y = y0; y <= y1; ++y) {
      const auto [lo, hi] = disc_row(wc, c, y);
      for (int x = x0; x <= x1; ++x) {
        if (x < lo || x > hi) { w.grid.set(x - x0, y - y0, true, 1e9); continue; }  // not perceived
        if (truth.blocked(x / k, y / k) && truth.obstacle_height(x / k, y / k) > altitude) {
          w.grid.set(x - x0, y - y0, true, 1e9);
          ++w.blocked;
        }
      }
    }
    // Movers are tracked: where one will be while the drone is near it is
    // predicted from its current velocity, over the window from half to one
    // and a half times the drone's straight-line arrival time there (plus 2 s),
    // with a margin growing with time. The arrival times span the distances
    // from the drone to the mover's predicted box.
    const double keep_free = 2 * (sc.drone.radius + sc.clearance) + 2 * p;
    for (const Mover& m : movers) {
      const double ext = std::hypot(m.hx, m.hy);
      const double d_near = std::max(0.0, (m.pos - c).norm() - ext);
      const double t_lo = 0.5 * d_near / sc.drone.cruise_speed;
      double t_hi = 2.0;
      for (int it = 0; it < 3; ++it) {  // the box grows with t_hi, and t_hi with the box's far side
        const double far = (m.pos - c).norm() + ext + m.vel.norm() * t_hi + 1.0 + 0.25 * m.speed * t_hi;
        t_hi = 1.5 * std::min(far, 2 * R) / sc.drone.cruise_speed + 2.0;
      }
      // Blocks the cells whose centres lie strictly inside the box.
      auto block = [&](double bx0, double by0, double bx1, double by1) {
        const int cx0 = std::max(x0, static_cast<int>(std::ceil(bx0 / p - 0.5))), cx1 = std::min(x1, static_cast<int>(std::floor(bx1 / p - 0.5)));
        const int cy0 = std::max(y0, static_cast<int>(std::ceil(by0 / p - 0.5))), cy1 = std::min(y1, static_cast<int>(std::floor(by1 / p - 0.5)));
        for (int y = cy0; y <= cy1; ++y)
          for (int x = cx0; x <= cx1; ++x) {
            const double cxm = (x + 0.5) * p, cym = (y + 0.5) * p;
            if (cxm <= bx0 || cxm >= bx1 || cym <= by0 || cym >= by1) continue;
            // Never around the drone itself: it can always start. What happens
            // there in the next seconds is for the hover and in-flight checks.
            if ((Vec2(cxm, cym) - c).norm() < keep_free) continue;
            if (!w.grid.blocked(x - x0, y - y0)) w.grid.set(x - x0, y - y0, true, 1e9);
          }
      };
      if (m.drone) {
        // Another drone's intent is known (drones share their planned legs, as
        // in UTM): where it will be is stamped along its route over the same
        // time window, with a small margin for braking and turning. A box
        // round its straight-line velocity, grown with its speed, would cover
        // most of the window at cruise speed and leave every drone waiting.
        // Giving way in flight keeps the separation the prediction misses.
        const double step = 0.5, pad = 0.5 * step * std::max(m.speed, sc.drone.cruise_speed);
        for (double t = t_lo;; t += step) {
          const double tt = std::min(t, t_hi);
          const Vec2 at = drone_position_after(*m.drone, tt);
          const double margin = 1.0 + p / 2 + pad + std::min(5.0, 0.05 * m.speed * tt);
          block(at.x() - m.hx - margin, at.y() - m.hy - margin, at.x() + m.hx + margin, at.y() + m.hy + margin);
          if (tt >= t_hi || m.drone->view.phase != Phase::cruise) break;
        }
        continue;
      }
      const Vec2 a = m.pos + m.vel * t_lo, e = m.pos + m.vel * t_hi;
      const double margin = 1.0 + 0.25 * m.speed * t_hi + p / 2;
      block(std::min(a.x(), e.x()) - m.hx - margin, std::min(a.y(), e.y()) - m.hy - margin, std::max(a.x(), e.x()) + m.hx + margin,
            std::max(a.y(), e.y()) + m.hy + margin);
    }
    return w;
  }

  planner::PlanResult timed_plan(planner::Planner& pl, const Vec2& a, const Vec2& b) {
    auto t0 = std::chrono::steady_clock::now();
    planner::PlanResult r = pl.plan(a, b);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    planner_us.push_back(us);
    plan_clock_us += us;
    return r;
  }

  // Plans the next leg inside the perceived window: straight to the goal if it
  // lies in the window and can be reached there; otherwise to the greedy stop
  // (see docs/simulation.md) minimising local path length plus the straight
  // line on to the goal, never within a third of the radius of an earlier stop.
  std::optional<std::vector<Vec2>> plan_in_window(const Drone& d, const Window& w, bool& final_leg, std::string& why, double* score_out = nullptr) {
    planner::PlannerDef def;
    def.clearance_m = sc.drone.radius + sc.clearance;
    planner::Planner pl(w.grid, def);
    const Vec2 s = d.view.position - w.origin;
    const double R = sc.perception_radius, p = w.grid.cell_size();
    auto to_world = [&](std::vector<Vec2> pts) {
      for (Vec2& q : pts) q += w.origin;
      return pts;
    };
    if ((d.goal - d.view.position).norm() <= R - 2 * p) {
      const planner::PlanResult r = timed_plan(pl, s, d.goal - w.origin);
      if (r.found()) {
        final_leg = true;
        if (score_out) *score_out = r.length;
        return to_world(r.waypoints);
      }
      if (r.status == planner::Status::invalid_endpoint && r.reason.rfind("start", 0) == 0) { why = r.reason; return std::nullopt; }
    }
    final_leg = false;
    // Candidate stops: the middle of every run of free cells (after clearance
    // inflation) on a ring just inside the window, so that every corridor
    // leaving the window offers one. A candidate near an earlier stop of the
    // journey pays a penalty of twice the radius: the drone prefers new ground
    // but can still back out of a dead end.
    struct Candidate {
      Vec2 at;
      double bound;   // lower bound of its score
      double penalty;
    };
    std::vector<Candidate> cands;
    const planner::Grid& free_grid = pl.search_grid();
    const double ring = R - 2.5 * p;
    const int samples = std::max(64, static_cast<int>(std::ceil(2 * std::numbers::pi * ring / (0.5 * p))));
    auto free_at = [&](const Vec2& q) {
      const Vec2 l = q - w.origin;
      const int cx = static_cast<int>(std::floor(l.x() / p)), cy = static_cast<int>(std::floor(l.y() / p));
      return free_grid.inside(cx, cy) && !free_grid.blocked(cx, cy);
    };
    auto point_at = [&](int k) -> Vec2 {  // a Vec2, not an Eigen expression of temporaries
      const double a = 2 * std::numbers::pi * k / samples;
      return d.view.position + ring * Vec2(std::cos(a), std::sin(a));
    };
    int start = 0;  // begin the sweep at a blocked sample so that runs do not wrap
    while (start < samples && free_at(point_at(start))) ++start;
    auto add = [&](int from, int to) {  // samples [from, to) form a free run
      const Vec2 c = point_at((from + to - 1) / 2);
      const Vec2 l = c - w.origin;
      const Vec2 snapped = w.origin + Vec2((std::floor(l.x() / p) + 0.5) * p, (std::floor(l.y() / p) + 0.5) * p);
      double penalty = 0;
      for (const Vec2& st : d.stops)
        if ((st - snapped).norm() < R / 3) penalty += 2 * R;
      cands.push_back({snapped, (snapped - d.view.position).norm() + (d.goal - snapped).norm() + penalty, penalty});
    };
    if (start == samples) {
      for (int k = 0; k < samples; k += samples / 16) add(k, k + 1);  // nothing blocks the ring: a few evenly
    } else {
      int run = -1;
      for (int i = 1; i <= samples; ++i) {
        const int k = (start + i) % samples;
        const bool f = i < samples && free_at(point_at(k));
        if (f && run < 0) run = start + i;
        if (!f && run >= 0) { add(run, start + i); run = -1; }
      }
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.bound < b.bound; });
    double best = std::numeric_limits<double>::infinity();
    std::vector<Vec2> best_path;
    for (const Candidate& c : cands) {
      if (c.bound >= best) break;  // no later candidate can do better
      const planner::PlanResult r = timed_plan(pl, s, c.at - w.origin);
      if (!r.found()) continue;
      const double score = r.length + (d.goal - c.at).norm() + c.penalty;
      if (score < best) { best = score; best_path = r.waypoints; }
    }
    if (best_path.empty()) { why = "no path out of the perceived window"; return std::nullopt; }
    if (score_out) *score_out = best;
    return to_world(best_path);
  }

  // Whether the battery no longer covers the rest of the mission: the routes to
  // the goal and from it home as far as perceived (unseen taken as free), with
  // their stops, the descent, drop and climb there, plus the reserve.
  bool must_turn_back(Drone& d) {
    const Vec2 home = sc.bases[static_cast<std::size_t>(d.view.base)].position;
    // Plenty left even for three times the straight ways: no need to plan.
    const double generous = flight_wh(3 * (d.goal - d.view.position).norm(), mass(d)) + flight_wh(3 * (home - d.goal).norm(), sc.drone.empty_mass) +
                            (climb_power_w(mass(d), sc.drone.climb_rate) * 2 * sc.layers.back() / sc.drone.climb_rate) / 3600;
    if (d.view.battery_wh >= generous + sc.drone.reserve * sc.drone.battery_wh) return false;
    planner::Planner& mem = memory(d, static_cast<std::size_t>(d.layer));
    const planner::PlanResult out = timed_plan(mem, d.view.position, d.goal);
    const double out_m = out.found() ? out.length : (d.goal - d.view.position).norm();
    // The way back is bounded by the way known to be free: retracing the way
    // out and the way flown so far (then on to the base, if it changed). A
    // way home through the memory could be shorter, but the memory takes what
    // it has not seen as free, so it may not exist. Checked at every stop,
    // this bound keeps the retrace home affordable the whole way.
    const double back_m = out_m + d.flown + (home - d.origin).norm();
    const double alt = d.view.altitude;
    const double need = flight_wh(out_m, mass(d)) + flight_wh(back_m, sc.drone.empty_mass) +
                        (hover_power_w(mass(d)) * (alt / sc.drone.descent_rate + 2.0) +
                         climb_power_w(sc.drone.empty_mass, sc.drone.climb_rate) * alt / sc.drone.climb_rate +
                         hover_power_w(sc.drone.empty_mass) * alt / sc.drone.descent_rate) / 3600;
    return d.view.battery_wh < need + sc.drone.reserve * sc.drone.battery_wh;
  }

  // Gives up the order (rejected with the reason) and heads home from here.
  void turn_back(Drone& d, const std::string& why) {
    reject_assigned(d, "aborted: " + why);
    head_home(d);
  }
  // The drone's order, if it still has one assigned, is rejected with `reason`.
  void reject_assigned(Drone& d, const std::string& reason) {
    if (d.order < 0 || orders[static_cast<std::size_t>(d.order)].state != OrderState::assigned) return;
    Order& o = orders[static_cast<std::size_t>(d.order)];
    o.state = OrderState::rejected;
    o.m.rejected = true;
    o.m.reason = reason;
    emit(EventType::order_rejected, d.view.id, o.def.id, reason, d.view.position);
  }
  // A new journey home from where the drone is.
  void head_home(Drone& d) {
    d.outbound = false;
    d.return_from = d.view.position;
    d.goal = sc.bases[static_cast<std::size_t>(d.view.base)].position;
    d.stops.clear();
    d.flown = 0;
    d.replans = 0;
    d.waits = 0;
  }

  // The drone's position keeps its clearance from the static obstacles of a layer.
  bool can_start(const Drone& d, double altitude) const {
    const double r = sc.drone.radius + sc.clearance, c = truth.cell_size();
    const Vec2 p = d.view.position;
    const int x0 = static_cast<int>(std::floor((p.x() - r) / c)), x1 = static_cast<int>(std::floor((p.x() + r) / c));
    const int y0 = static_cast<int>(std::floor((p.y() - r) / c)), y1 = static_cast<int>(std::floor((p.y() + r) / c));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (!truth.inside(x, y) || !truth.blocked(x, y) || truth.obstacle_height(x, y) <= altitude) continue;
        const double gx = std::max({x * c - p.x(), 0.0, p.x() - (x + 1) * c}), gy = std::max({y * c - p.y(), 0.0, p.y() - (y + 1) * c});
        if (gx * gx + gy * gy < r * r) return false;
      }
    return true;
  }

  // Another airborne drone is on `layer` next to d, or will pass it within the
  // next seconds (at its current velocity), or a moving obstacle that reaches
  // that high can get there: a drone changing to that layer at a stop would
  // appear beside it, since the change takes no ground distance.
  bool layer_taken_here(const Drone& d, std::size_t layer) const {
    const double guard = 2 * (sc.drone.radius + sc.clearance) + 2.0, horizon = 4.0;
    bool taken = false;
    // A moving obstacle taller than the layer that comes within the guard in
    // those seconds, along its route. (Any mover within its reach would be too
    // wary: one shuttling past a delivery point would hold a drone climbing
    // back from it for ever.)
    const Vec2 c = d.view.position;
    for (const Moving& m : moving) {
      if (m.def.height <= sc.layers[layer]) continue;
      const double hx = m.def.width / 2 + guard, hy = m.def.depth / 2 + guard;
      if ((m.pos - c).norm() > m.def.speed * horizon + std::hypot(hx, hy)) continue;  // cannot get there
      for (double t = 0; t <= horizon + 0.25; t += 0.25) {
        const Vec2 q = route_position_after(m, t);
        if (std::abs(q.x() - c.x()) < hx && std::abs(q.y() - c.y()) < hy) return true;
      }
    }
    near(d.view.position, guard + horizon * sc.drone.cruise_speed, [&](const Drone& o) {
      if (taken || o.view.id == d.view.id || !o.body->IsEnabled() || o.layer != static_cast<int>(layer)) return;
      const Vec2 rel = o.view.position - d.view.position, v = o.view.velocity;
      const double vv = v.squaredNorm(), t = vv > 0 ? std::clamp(-rel.dot(v) / vv, 0.0, horizon) : 0.0;
      if ((rel + v * t).norm() < guard) taken = true;
    });
    return taken;
  }
  // A layer d may take at this stop: its own, or one it is not stuck on and
  // no other drone holds here.
  bool layer_open(const Drone& d, std::size_t layer) const {
    if (!can_start(d, sc.layers[layer])) return false;
    return static_cast<int>(layer) == d.layer || !layer_taken_here(d, layer);
  }

  // What the drone has perceived, per layer, as the grid of a planner over the
  // whole map: cells it has not seen are free (the free-space assumption),
  // cells it has seen hold what it saw, updated in place at every stop.
  planner::Planner& memory(Drone& d, std::size_t layer) {
    auto& slots = sc.fleet_memory ? fleet_memory : d.memory;
    if (slots.size() < sc.layers.size()) slots.resize(sc.layers.size());
    auto& m = slots[layer];
    if (!m) {
      planner::PlannerDef def;
      def.clearance_m = sc.drone.radius + sc.clearance;
      m = std::make_unique<planner::Planner>(planner::Grid(truth.width() * refine, truth.height() * refine, truth.cell_size() / refine), def);
    }
    return *m;
  }
  // Updates the drone's memory from its window, and returns the number of
  // static obstacle cells it sees on each layer (for the paper's heuristic).
  std::vector<int> remember(Drone& d) {
    // Looking again from the same place at the same static world (a drone
    // waiting) adds nothing to the memory: memories only ever take the truth,
    // so a shared one cannot have drifted from it meanwhile.
    if (d.remembered && d.remembered_at == d.view.position && d.remembered_version == map_version) return d.remembered_counts;
    const WindowCells wc = window_cells(d.view.position);
    const std::size_t layers = sc.layers.size();
    std::vector<const planner::Grid*> mem(layers);
    std::vector<std::vector<planner::CellChange>> changes(layers);
    std::vector<int> counts(layers, 0);
    for (std::size_t l = 0; l < layers; ++l) mem[l] = &memory(d, l).grid();
    for (int y = wc.y0; y <= wc.y1; ++y) {
      const auto [lo, hi] = disc_row(wc, d.view.position, y);
      for (int x = lo; x <= hi; ++x) {
        const bool tb = truth.blocked(x / wc.k, y / wc.k);
        const double h = tb ? truth.obstacle_height(x / wc.k, y / wc.k) : 0.0;
        for (std::size_t l = 0; l < layers; ++l) {
          const bool b = tb && h > sc.layers[l];
          counts[l] += b;
          if (mem[l]->blocked(x, y) != b) changes[l].push_back({{x, y}, b, 1e9});
        }
      }
    }
    for (std::size_t l = 0; l < layers; ++l) memory(d, l).update(changes[l]);
    d.remembered = true;
    d.remembered_at = d.view.position;
    d.remembered_version = map_version;
    d.remembered_counts = counts;
    return counts;
  }

  // The next leg on `layer`: the path through what the drone has perceived (the
  // unseen taken as free) to the goal, flown as far as it stays in the window.
  // The leg itself is planned in the window, with movers where they will be.
  // Returns the leg, or nothing with `why`; `static_ok` tells whether the leg
  // would exist without the movers.
  std::optional<std::vector<Vec2>> leg_toward_goal(Drone& d, std::size_t layer, bool& final_leg, std::string& why, bool* static_ok, double* length,
                                                   double* route_length = nullptr) {
    planner::PlanResult route = timed_plan(memory(d, layer), d.view.position, d.goal);
    if (route_length) *route_length = route.found() ? route.length : std::numeric_limits<double>::infinity();
    if (!route.found()) {
      why = "no path to the goal through what it has perceived";
      return std::nullopt;
    }
    // Where the route leaves the window (a little inside its edge).
    const double q = truth.cell_size() / refine, R = sc.perception_radius;
    const double rho = std::max(q, R - (sc.drone.radius + sc.clearance) - 3 * q);
    const Vec2 c = d.view.position;
    Vec2 exit = d.goal;
    final_leg = true;
    double prefix = 0;  // length of the route up to the exit
    for (std::size_t i = 0; i + 1 < route.waypoints.size(); ++i) {
      const Vec2 a = route.waypoints[i], b = route.waypoints[i + 1];
      if ((b - c).norm() <= rho) { prefix += (b - a).norm(); continue; }
      // First crossing of |a + t (b - a) - c| = rho with t in [0, 1]; a is inside.
      const Vec2 u = b - a, f = a - c;
      const double A = u.squaredNorm(), B = 2 * f.dot(u), C = f.squaredNorm() - rho * rho;
      const double t = A > 0 ? (-B + std::sqrt(std::max(0.0, B * B - 4 * A * C))) / (2 * A) : 0;
      exit = a + std::clamp(t, 0.0, 1.0) * u;
      prefix += (exit - a).norm();
      final_leg = false;
      break;
    }
    const double alt = sc.layers[layer];
    auto plan_leg = [&]() -> planner::PlanResult {
      const Window w = perceive(d, alt, true);
      planner::PlannerDef def;
      def.clearance_m = sc.drone.radius + sc.clearance;
      planner::Planner pl(w.grid, def);
      planner::PlanResult r = timed_plan(pl, d.view.position - w.origin, exit - w.origin);
      for (Vec2& v : r.waypoints) v += w.origin;
      return r;
    };
    planner::PlanResult leg = plan_leg();
    if (static_ok) {
      // Without the movers the leg would be the route's own prefix (a part of a
      // shortest path is shortest, and inside the window the memory is what was
      // just perceived), so the comparison needs no second plan.
      *static_ok = !leg.found() || leg.length > 1.2 * prefix + 2 * q;
    }
    if (!leg.found()) {
      why = leg.status == planner::Status::invalid_endpoint ? leg.reason : "movers block the way out of the window";
      return std::nullopt;
    }
    if (length) *length = leg.length + (route.length - (exit - route.waypoints.front()).norm());
    return leg.waypoints;
  }

  // How long a waiting drone hovers before it looks again: the perception
  // time, growing to four times it over a long wait (a queue for a pad moves
  // slowly, and every look is a plan). Hover checks still run meanwhile.
  double wait_seconds(const Drone& d) const { return sc.perception_time * (1.0 + std::min(d.waits, 12) / 4.0); }

  // At a stop (or after takeoff): remember what it sees, choose the layer,
  // plan the next leg.
  void perceive_and_plan(Drone& d) {
    // A mover about to reach it comes first: the planner keeps the drone's own
    // surroundings open (it must be able to start), so it would not steer clear.
    if (d.body->IsEnabled() && hover_threatened(d) && evade(d)) return;
    const double clock_at_start = plan_clock_us;
    if (d.outbound && must_turn_back(d)) turn_back(d, "battery low: returning to base");
    const std::vector<int> counts = remember(d);
    int layer = d.layer;
    if (sc.layer_by_fewest_cells) {
      // The paper's heuristic: the altitude whose window has the fewest obstacle cells.
      int best_cells = -1;
      for (std::size_t k = 0; k < sc.layers.size(); ++k) {
        if (!layer_open(d, k)) continue;  // stuck there, or another drone is there
        if (best_cells < 0 || counts[k] < best_cells) { best_cells = counts[k]; layer = static_cast<int>(k); }
      }
    } else {
      // The alternative: the shortest way on every layer, with the climb.
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < sc.layers.size(); ++k) {
        if (!layer_open(d, k)) continue;
        const planner::PlanResult r = timed_plan(memory(d, k), d.view.position, d.goal);
        if (!r.found()) continue;
        const double len = r.length + std::abs(sc.layers[k] - d.view.altitude) * sc.drone.cruise_speed / sc.drone.climb_rate;
        if (len < best) { best = len; layer = static_cast<int>(k); }
      }
    }
    bool final_leg = false, static_ok = false;
    std::string why;
    double here = 0;  // the way round the static world on the chosen layer, m
    auto legs = leg_toward_goal(d, static_cast<std::size_t>(layer), final_leg, why, &static_ok, nullptr, &here);
    if (!legs && d.outbound && why.rfind("no path to the goal", 0) == 0) {
      // The destination turned out unreachable: give it up and go home.
      turn_back(d, "destination unreachable as perceived");
      legs = leg_toward_goal(d, static_cast<std::size_t>(layer), final_leg, why, &static_ok, nullptr, &here);
    }
    if (static_ok && d.outbound && (d.goal - d.view.position).norm() <= sc.perception_radius) {
      // Movers are in the way, the destination in sight: if no gap ever opens
      // over it for the way down and up, waiting for one is pointless.
      const double alt = sc.layers[static_cast<std::size_t>(layer)];
      if (!column_clear_from(d.goal, alt / sc.drone.descent_rate + kDeliverSeconds + alt / sc.drone.climb_rate, kColumnLookahead)) {
        turn_back(d, "the way down to the destination is never clear of moving obstacles");
        legs = leg_toward_goal(d, static_cast<std::size_t>(layer), final_leg, why, &static_ok, nullptr, &here);
      }
    }
    if (static_ok && sc.layers.size() > 1) {
      // Movers block this layer's way (other drones, mostly: traffic gathers on
      // the layer the heuristic prefers). Another layer may be clear here: a
      // climb or descent of some seconds beats hovering in a jam, and drones
      // waiting for each other on one layer never clear it. Layers in the
      // heuristic's order. One whose way round the static world, with the
      // climb counted as flight (as the layer alternative does), is longer by
      // more than the waiting so far and the next wait would cover is no
      // better than waiting.
      std::vector<std::size_t> order;
      for (std::size_t k = 0; k < sc.layers.size(); ++k)
        if (static_cast<int>(k) != layer && layer_open(d, k)) order.push_back(k);
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return counts[a] < counts[b]; });
      for (std::size_t k : order) {
        const double climb_m = std::abs(sc.layers[k] - d.view.altitude) * sc.drone.cruise_speed / sc.drone.climb_rate;
        const double waiting_m = sc.drone.cruise_speed * wait_seconds(d) * (d.waits + 1);
        bool fl = false, ok = false;
        std::string why_k;
        double there = 0;
        auto legs_k = leg_toward_goal(d, k, fl, why_k, &ok, nullptr, &there);
        if (!legs_k || ok || !(there + climb_m <= 1.2 * here + waiting_m)) continue;
        legs = std::move(legs_k);
        final_leg = fl;
        static_ok = false;
        layer = static_cast<int>(k);
        emit(EventType::replanned, d.view.id, d.view.order, "changing layer: movers block the way on this one", d.view.position);
        break;
      }
    }
    if (static_ok && d.waits < kMaxWaits) {
      // Blocked, or sent far round, only by where movers may be: hover and
      // look again rather than wander off.
      ++d.waits;
      emit(EventType::replanned, d.view.id, d.view.order, "waiting for a moving obstacle", d.view.position);
      start_phase(d, Phase::perceive, wait_seconds(d));
      return;
    }
    if (!legs) {
      // Still blocked after waiting: take the best greedy stop on the window's edge.
      const Window w = perceive(d, sc.layers[static_cast<std::size_t>(layer)]);
      std::string why2;
      legs = plan_in_window(d, w, final_leg, why2);
      if (!legs && static_ok) {
        // Only movers (other drones, moving obstacles) are in the way, and
        // they move on: keep hovering rather than give the drone up. On the
        // way out it gives the order up after a long wait (the way home is
        // then planned afresh, as any other).
        if (d.outbound && ++d.waits > 4 * kMaxWaits) {
          turn_back(d, "way blocked by traffic");
          d.waits = 0;
        } else {
          emit(EventType::replanned, d.view.id, d.view.order, "waiting for a moving obstacle", d.view.position);
        }
        start_phase(d, Phase::perceive, wait_seconds(d));
        return;
      }
      if (!legs) { fail(d, why.empty() ? why2 : why); return; }
    }
    ++layer_choices[static_cast<std::size_t>(layer)];
    if (layer != d.layer || d.view.altitude != sc.layers[static_cast<std::size_t>(layer)]) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f m -> %.1f m", d.view.altitude, sc.layers[static_cast<std::size_t>(layer)]);
      if (d.view.altitude > 0) emit(EventType::altitude_changed, d.view.id, d.view.order, buf, d.view.position);
      set_layer(d, layer);
    }
    ++d.replans;
    d.waits = 0;
    d.legs = std::move(*legs);
    d.plan_us = plan_clock_us - clock_at_start;
    ++d.plan_version;
    d.leg = 1;
    d.final_leg = final_leg;
    emit(EventType::replanned, d.view.id, d.view.order, final_leg ? "to goal" : "to stop", d.legs.back());
    start_phase(d, Phase::cruise, 0);
  }

  // Beyond the paper, in flight: if a moving obstacle's footprint, grown by the
  // clearance and by how far it moves in 2 s, meets the next 3 s of the path,
  // brake and replan at once.
  bool threatened(const Drone& d) const {
    const std::vector<Mover>& movers = movers_for(d, d.view.altitude, 2 * 3.0 * sc.drone.cruise_speed + 10);
    if (movers.empty()) return false;
    // Points of the path over the next 3 s, at 0.25 s intervals, at cruise speed.
    const double v = sc.drone.cruise_speed, step_t = 0.25;
    Vec2 at = d.view.position;
    std::size_t k = d.leg;
    // Past the end of the leg it hovers there (at a stop it waits in place).
    for (double t = step_t; t <= 3.0; t += step_t) {
      double left = v * step_t;
      while (k < d.legs.size() && left > 0) {
        const double len = (d.legs[k] - at).norm();
        if (len <= left) { left -= len; at = d.legs[k]; ++k; }
        else { at += (d.legs[k] - at) * (left / len); left = 0; }
      }
      for (const Mover& m : movers) {
        // Too far to meet the path in these 3 s (a drone may speed up to
        // cruise): skip the prediction.
        const double reach = (v + (m.drone ? sc.drone.cruise_speed : m.speed)) * 3.0 + m.hx + m.hy + 2 * (sc.drone.radius + sc.clearance + 0.3 * m.speed);
        if ((m.pos - d.view.position).norm() > reach) continue;
        // Where perception predicted it could be then, shrunk to its core: the
        // check fires only when a mover leaves its predicted track.
        const Vec2 c = mover_position_after(m, t);
        const double grow = sc.drone.radius + sc.clearance + 0.1 * m.speed * t;
        if (std::abs(at.x() - c.x()) < m.hx + grow && std::abs(at.y() - c.y()) < m.hy + grow) return true;
      }
    }
    return false;
  }

  // A hovering drone (perceiving, or waiting) that a mover will reach within
  // 3 s moves out of the way: a short escape leg, free of static obstacles, in
  // the direction that keeps farthest from the movers' predicted positions.
  bool hover_threatened(const Drone& d) const {
    for (const Mover& m : movers_for(d, d.view.altitude, 6 * sc.drone.cruise_speed)) {
      const double reach = (m.drone ? sc.drone.cruise_speed : m.speed) * 3.0 + m.hx + m.hy + 2 * (sc.drone.radius + sc.clearance + 0.5 + 0.3 * m.speed);
      if ((m.pos - d.view.position).norm() > reach) continue;  // cannot reach it in 3 s
      for (double t = 0; t <= 3.0; t += 0.25) {
        const Vec2 c = mover_position_after(m, t);
        const double grow = sc.drone.radius + sc.clearance + 0.5 + 0.1 * m.speed * t;
        if (std::abs(d.view.position.x() - c.x()) < m.hx + grow && std::abs(d.view.position.y() - c.y()) < m.hy + grow) return true;
      }
    }
    return false;
  }
  bool evade(Drone& d, const char* why = "evading a moving obstacle") {
    // No way out a moment ago: the search is costly, and nothing changes fast.
    if (now < d.evade_retry_at) return false;
    const std::vector<Mover> ms = movers_for(d, d.view.altitude, 6 * sc.drone.cruise_speed, true);  // a copy: perceive() refills the buffer
    const Window w = perceive(d, d.view.altitude, false);
    const planner::Grid free_space = w.grid.inflated(sc.drone.radius + sc.clearance);
    const double r = sc.drone.radius + sc.clearance, a = sc.drone.acceleration, vmax = sc.drone.cruise_speed;
    double best = -std::numeric_limits<double>::infinity();
    Vec2 target = d.view.position;
    // Where each drone nearby will be over the next 8 s if it flies on. It
    // may be slower: it gives way to an evading drone, and may stop anywhere
    // short of that (so an escape must keep clear of every point it could
    // have reached by then, not only of where it would be).
    constexpr double kHorizon = 8.0, kStep = 0.25;
    constexpr int kSamples = static_cast<int>(kHorizon / kStep) + 1;
    std::vector<Vec2> traj;
    traj.reserve(ms.size() * kSamples);
    for (const Mover& m : ms)
      if (m.drone)
        for (int i = 0; i < kSamples; ++i) traj.push_back(drone_position_after(*m.drone, i * kStep));
    for (double dist : {2 * r + 6, 2 * r + 14})
      for (int k = 0; k < 16; ++k) {
        const double ang = 2 * std::numbers::pi * k / 16;
        const Vec2 dir(std::cos(ang), std::sin(ang)), q = d.view.position + dist * dir;
        const std::vector<Vec2> seg{d.view.position - w.origin, q - w.origin};
        if (!planner::path_is_free(free_space, seg, true)) continue;
        // The closest the manoeuvre comes to any mover over the next 8 s: the
        // drone accelerates along the leg, then hovers at its end.
        double worst = std::numeric_limits<double>::infinity(), closest_drone = std::numeric_limits<double>::infinity();
        for (int i = 0; i < kSamples; ++i) {
          const double t = i * kStep;
          const double travelled = std::min(dist, t < vmax / a ? 0.5 * a * t * t : vmax * vmax / (2 * a) + vmax * (t - vmax / a));
          const Vec2 at = d.view.position + travelled * dir;
          std::size_t n = 0;  // index of the drone's samples in traj
          for (const Mover& m : ms) {
            const Vec2 c = m.drone ? traj[n * kSamples + static_cast<std::size_t>(i)] : mover_position_after(m, t);
            const double gx = std::max(0.0, std::abs(at.x() - c.x()) - m.hx), gy = std::max(0.0, std::abs(at.y() - c.y()) - m.hy);
            worst = std::min(worst, std::hypot(gx, gy) - r);
            if (!m.drone) continue;
            if (i > 0)
              for (int j = 0; j <= i; ++j) closest_drone = std::min(closest_drone, (at - traj[n * kSamples + static_cast<std::size_t>(j)]).norm());
            ++n;
          }
        }
        // An escape that keeps its separation from every drone goes first;
        // failing that, the one that comes least close to one.
        const double score = closest_drone >= separation_guard() ? worst : std::min(worst, closest_drone) - 1e6;
        if (score > best) { best = score; target = q; }
      }
    if (target == d.view.position) {
      d.evade_retry_at = now + 1.0;
      return false;
    }
    d.legs = {d.view.position, target};
    d.plan_us = 0;
    ++d.plan_version;
    d.leg = 1;
    d.final_leg = false;
    d.evading = true;
    emit(EventType::replanned, d.view.id, d.view.order, why, target);
    start_phase(d, Phase::cruise, 0);
    return true;
  }

  // Where drone o will be after t seconds if it flies its current leg as
  // planned: speeding up to cruise (or holding its speed while it gives way)
  // and stopping at the leg's end. Traffic is predicted by the legs drones
  // fly, which the fleet shares, not by straight lines: a drone bound for a
  // stop nearby stops there.
  Vec2 drone_position_after(const Drone& o, double t) const {
    if (o.view.phase != Phase::cruise || o.leg >= o.legs.size()) return o.view.position;
    const double v0 = o.view.velocity.norm(), vc = std::isfinite(o.speed_cap) ? v0 : sc.drone.cruise_speed, a = sc.drone.acceleration;
    double left;
    if (v0 >= vc) left = v0 * t;
    else {
      const double tc = (vc - v0) / a;
      left = t <= tc ? v0 * t + 0.5 * a * t * t : v0 * tc + 0.5 * a * tc * tc + vc * (t - tc);
    }
    Vec2 at = o.view.position;
    for (std::size_t k = o.leg; k < o.legs.size(); ++k) {
      const double len = (o.legs[k] - at).norm();
      if (len >= left) return len > 0 ? at + (o.legs[k] - at) * (left / len) : at;
      left -= len;
      at = o.legs[k];
    }
    return at;
  }

  // Distance two drones keep when they can: their separation plus a margin.
  double separation_guard() const { return 2 * sc.drone.radius + sc.clearance + 0.75; }

  // Hardest braking a drone does to give way, m/s^2.
  double brake_decel() const { return 2 * sc.drone.acceleration; }

  // Tactical separation, beyond the paper: a cruising drone gives way to the
  // drones it would otherwise come too close to within the time it needs to
  // stop plus 2 s. It gives way to a drone that is hovering (perceiving,
  // waiting) or has slowed to give way itself, and to a cruising drone with a
  // lower id: a fixed right of way, so two drones never both wait for the
  // other. Giving way is slowing along its own path, which stays obstacle-free;
  // a drone that has to stop for another standing in its way is then caught by
  // the in-flight check and replans round it. Sets d.speed_cap (infinite: no
  // one to give way to).
  void give_way(Drone& d) {
    d.speed_cap = std::numeric_limits<double>::infinity();
    if (d.evading || d.leg >= d.legs.size()) return;  // an escape from a mover goes first
    const Vec2 pa = d.view.position, to = d.legs[d.leg] - pa;
    if (to.norm() < 1e-6) return;
    const Vec2 u = to / to.norm();
    const double sa = d.view.velocity.norm(), vmax = sc.drone.cruise_speed, bd = brake_decel();
    const double guard = separation_guard();
    const double horizon = std::max(sa, vmax) / bd + 2.0;
    // The drone's way along u over the horizon if it now brakes to `target`
    // (or, for target > its speed, speeds up to it).
    auto travelled = [&](double target, double t) {
      const double rate = target < sa ? -bd : sc.drone.acceleration;
      const double tc = std::abs(target - sa) / (target < sa ? bd : sc.drone.acceleration);
      if (t <= tc) return sa * t + 0.5 * rate * t * t;
      return sa * tc + 0.5 * rate * tc * tc + target * (t - tc);
    };
    const double keep = std::min(vmax, std::max(sa, sa + sc.drone.acceleration * 0.5));
    const double range = guard + (vmax + keep) * horizon;
    // The drones d gives way to that it may meet, and whether d keeps only a
    // stopping distance from one (one that gives way to d could still stop
    // dead in its way, as the in-flight check stops a drone).
    std::vector<std::pair<const Drone*, bool>> rivals;
    near(pa, range, [&](const Drone& o) {
      if (o.view.id == d.view.id || !o.body->IsEnabled() || o.layer != d.layer) return;
      const bool o_holds = o.view.phase != Phase::cruise || o.evading || o.speed_cap < 0.5 || o.view.velocity.norm() < 0.5;
      const bool may_stop = !o_holds && o.view.id > d.view.id;  // it gives way to d
      // Cheap filter: the closest approach at constant velocities, with room for braking.
      const Vec2 p = o.view.position - pa, w = (may_stop ? Vec2(0, 0) : o.view.velocity) - u * keep;
      const double ww = w.squaredNorm(), t = ww > 0 ? std::clamp(-p.dot(w) / ww, 0.0, horizon) : 0.0;
      if ((p + w * t).norm() < guard + keep * keep / (2 * bd) + 1.0) rivals.emplace_back(&o, may_stop);
    });
    if (rivals.empty()) return;
    auto clear_at = [&](double target) {
      for (double t = 0; t <= horizon + 1e-9; t += 0.25) {
        const Vec2 a = pa + u * travelled(target, t);
        for (const auto& [o, may_stop] : rivals) {
          const Vec2 b = may_stop ? o->view.position : drone_position_after(*o, t);
          if ((a - b).norm() < guard) {
            // Already this close and not closing: leaving is allowed.
            if ((t == 0 || may_stop) && (o->view.position - pa).dot(u * target - (may_stop ? Vec2(0, 0) : o->view.velocity)) <= 0) continue;
            return false;
          }
        }
      }
      return true;
    };
    for (double target : {keep, 0.5 * sa, 0.0})
      if (clear_at(target)) {
        if (target < keep) d.speed_cap = target;
        return;
      }
    d.speed_cap = 0.0;
  }

  // Flight controller: toward the next waypoint at cruise speed, slowing for
  // the turn there (the sharper the deflection, the slower), never overshooting.
  void fly(Drone& d) {
    const b2Vec2 bp = d.body->GetPosition();
    const Vec2 pos(bp.x, bp.y);
    if (!d.outbound && !d.evading) {
      // Coming home (a stop near the base included): take the pad, or hover
      // outside its surroundings until it is free. (An escape from a mover
      // is flown first.)
      const auto b = static_cast<std::size_t>(d.view.base);
      if ((pos - sc.bases[b].position).norm() < pad_hold_radius()) {
        if (pad_owner[b] < 0) pad_owner[b] = d.view.id;
        if (pad_owner[b] != d.view.id) {
          d.body->SetLinearVelocity(b2Vec2(0, 0));
          d.holding_for_pad = true;
          return;
        }
      }
    }
    d.holding_for_pad = false;
    const Vec2 wp = d.legs[d.leg];
    const Vec2 to = wp - pos;
    const double dist = to.norm();
    const b2Vec2 bv = d.body->GetLinearVelocity();
    const double speed = std::hypot(bv.x, bv.y);
    if (dist < 1e-3 || dist <= speed * dt * 0.5) {
      d.body->SetTransform(b2Vec2(static_cast<float>(wp.x()), static_cast<float>(wp.y())), 0);
      if (d.leg + 1 < d.legs.size()) { ++d.leg; return; }
      arrive(d);
      return;
    }
    double v_turn = 0;  // speed allowed at the waypoint
    if (d.leg + 1 < d.legs.size()) {
      const Vec2 next = d.legs[d.leg + 1] - wp;
      const double cosang = to.dot(next) / (dist * std::max(1e-9, next.norm()));
      v_turn = sc.drone.cruise_speed * std::max(0.15, 0.5 * (1 + cosang));
      // The yaw rate bounds how fast it can turn: the turn takes angle / yaw_rate
      // seconds, during which it should drift at most a metre off the corner.
      const double turn_s = std::acos(std::clamp(cosang, -1.0, 1.0)) * 180 / std::numbers::pi / sc.drone.yaw_rate;
      if (turn_s > 0) v_turn = std::min(v_turn, 1.0 / turn_s);
    }
    const double a = sc.drone.acceleration;
    double v = std::min({sc.drone.cruise_speed, std::sqrt(v_turn * v_turn + 2 * a * dist), speed + a * dt, dist / dt});
    // Giving way to traffic: down to the cap, braking no harder than it can.
    if (v > d.speed_cap) v = std::max(d.speed_cap, std::min(v, speed - brake_decel() * dt));
    const Vec2 vel = to / dist * v;
    d.body->SetLinearVelocity(b2Vec2(static_cast<float>(vel.x()), static_cast<float>(vel.y())));
  }

  void arrive(Drone& d) {
    d.body->SetLinearVelocity(b2Vec2(0, 0));
    d.evading = false;
    if (!d.final_leg) {
      d.stops.push_back(d.legs.back());
      emit(EventType::stop_reached, d.view.id, d.view.order, "", d.legs.back());
      start_phase(d, Phase::perceive, sc.perception_time);
      return;
    }
    // Going down (and, to deliver, up again) the drone passes every altitude
    // under its layer and cannot step aside: it waits, hovering, until no
    // moving obstacle will come to its column in that time.
    const double down = d.view.altitude / sc.drone.descent_rate;
    const double vertical = d.outbound ? down + kDeliverSeconds + d.view.altitude / sc.drone.climb_rate : down;
    if (!column_clear(d, vertical)) {
      // The routes are published, so the wait is known: hover until the
      // column will be clear for the whole way down (and up). A destination
      // no gap in the traffic ever opens over is given up at once, rather
      // than after hovering the battery down.
      const std::optional<double> from = column_clear_from(d.view.position, vertical, kColumnLookahead);
      if (!from && d.outbound) {
        turn_back(d, "the way down to the destination is never clear of moving obstacles");
        start_phase(d, Phase::perceive, sc.perception_time);
        return;
      }
      emit(EventType::replanned, d.view.id, d.view.order, "waiting for a moving obstacle to clear the way down", d.view.position);
      start_phase(d, Phase::perceive, from ? *from : sc.perception_time);
      return;
    }
    if (d.outbound) start_phase(d, Phase::descend, down);
    else start_phase(d, Phase::land, down);
  }

  // The waypoint a mover heads for once it reaches waypoint `next`: round a
  // loop, or back and forth, turning round at either end.
  static void next_waypoint(const MovingObstacleDef& def, std::size_t& next, int& direction) {
    const std::size_t n = def.route.size();
    if (def.loop) {
      next = (next + 1) % n;
      return;
    }
    if ((direction > 0 && next + 1 == n) || (direction < 0 && next == 0)) direction = -direction;
    next = static_cast<std::size_t>(static_cast<int>(next) + direction);
  }

  // Where mover m will be after t seconds on its route. A moving obstacle's
  // route is published, as a crane's operating area is (a NOTAM), so this is
  // known; perception and the in-flight checks still see only where a mover
  // is and how fast it goes.
  Vec2 route_position_after(const Moving& m, double t) const {
    Vec2 pos = m.pos;
    std::size_t next = m.next;
    int direction = m.direction;
    if (m.def.speed > 0) advance_on_route(m.def, m.def.speed * t, pos, next, direction);
    return pos;
  }
  // Moves a point `distance` m along the route from pos, heading for waypoint
  // `next` in `direction`, round the route's turns.
  static void advance_on_route(const MovingObstacleDef& def, double distance, Vec2& pos, std::size_t& next, int& direction) {
    double left = distance;
    for (int guard = 0; left > 0 && guard < 10000; ++guard) {
      const Vec2 target = def.route[next];
      const double dist = (target - pos).norm();
      if (dist > left) { pos += (target - pos) * (left / dist); return; }
      left -= dist;
      pos = target;
      next_waypoint(def, next, direction);
    }
  }
  // No moving obstacle comes within the clearance (plus a metre) of the
  // drone's column over the next `seconds`, following its published route.
  bool column_clear(const Drone& d, double seconds) const {
    const Vec2 c = d.view.position;
    const double margin = sc.drone.radius + sc.clearance + 1.0;
    for (const Moving& m : moving) {
      const double hx = m.def.width / 2 + margin, hy = m.def.depth / 2 + margin;
      if ((m.pos - c).norm() > m.def.speed * seconds + std::hypot(hx, hy)) continue;  // cannot get there
      for (double t = 0; t <= seconds + 0.25; t += 0.25) {
        const Vec2 q = route_position_after(m, t);
        if (std::abs(q.x() - c.x()) < hx && std::abs(q.y() - c.y()) < hy) return false;
      }
    }
    return true;
  }

  // The earliest time (s from now, at most `lookahead`) from which no moving
  // obstacle comes to the column over c for `seconds`, as column_clear checks
  // it, following the published routes; nothing if there is none.
  std::optional<double> column_clear_from(const Vec2& c, double seconds, double lookahead) const {
    constexpr double step = 0.25;
    const double margin = sc.drone.radius + sc.clearance + 1.0;
    // Only movers whose route comes near the column; each is walked along its
    // route step by step (the routes are short, the look-ahead long).
    struct Walker {
      const Moving* m;
      Vec2 pos;
      std::size_t next;
      int direction;
      double hx, hy;
    };
    std::vector<Walker> walkers;
    for (const Moving& m : moving) {
      const double hx = m.def.width / 2 + margin, hy = m.def.depth / 2 + margin;
      double x0 = m.pos.x(), x1 = x0, y0 = m.pos.y(), y1 = y0;
      for (const Vec2& q : m.def.route) {
        x0 = std::min(x0, q.x()); x1 = std::max(x1, q.x());
        y0 = std::min(y0, q.y()); y1 = std::max(y1, q.y());
      }
      if (c.x() <= x0 - hx || c.x() >= x1 + hx || c.y() <= y0 - hy || c.y() >= y1 + hy) continue;  // never there
      walkers.push_back({&m, m.pos, m.next, m.direction, hx, hy});
    }
    const int samples = static_cast<int>((lookahead + seconds) / step) + 2;
    const int window = static_cast<int>(std::floor((seconds + step) / step)) + 1;  // the samples column_clear looks at
    int run = 0;
    for (int i = 0; i < samples; ++i) {
      bool busy = false;
      for (Walker& w : walkers) {
        if (i > 0 && w.m->def.speed > 0) advance_on_route(w.m->def, w.m->def.speed * step, w.pos, w.next, w.direction);
        busy = busy || (std::abs(w.pos.x() - c.x()) < w.hx && std::abs(w.pos.y() - c.y()) < w.hy);
      }
      run = busy ? 0 : run + 1;
      if (run < window) continue;
      const double start = (i - window + 1) * step;
      return start <= lookahead ? std::optional<double>(start) : std::nullopt;
    }
    return std::nullopt;
  }

  // Records a completed journey with its ratio to the optimum with full
  // knowledge of the static world (the best layer's shortest path).
  JourneyMetrics record_journey(const Drone& d, const Vec2& from, const Vec2& to) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < sc.layers.size(); ++k) {
      const planner::PlanResult opt = global_planner(static_cast<int>(k)).plan(from, to);
      if (opt.found()) best = std::min(best, opt.length);
    }
    JourneyMetrics j{d.view.id, d.view.order, d.outbound, static_cast<int>(d.stops.size()), d.replans, d.flown, 0, 1.0};
    if (std::isfinite(best) && best > 0) { j.optimum_m = best; j.greedy_ratio = d.flown / best; }
    journeys.push_back(j);
    return j;
  }

  void finish_order(Drone& d) {
    Order& o = orders[static_cast<std::size_t>(d.order)];
    o.state = OrderState::delivered;
    o.m.delivered = true;
    o.m.flight_s = now - o.takeoff_time;
    o.m.distance_m = d.flown;
    o.m.stops = static_cast<int>(d.stops.size());
    o.m.replans = d.replans;
    o.m.on_time = !o.def.deadline || now <= *o.def.deadline;
    o.m.greedy_ratio = record_journey(d, sc.bases[static_cast<std::size_t>(d.view.base)].position, o.def.destination).greedy_ratio;
    emit(EventType::delivered, d.view.id, o.def.id, o.m.on_time ? "on time" : "late", d.view.position);
  }

  void timed_phase_done(Drone& d) {
    switch (d.view.phase) {
      case Phase::takeoff:
        // Coming up into a layer beside a drone that is there: climb on slowly.
        if (layer_taken_here(d, 0)) { d.phase_until = now + 1.0; break; }
        d.view.altitude = sc.layers[0];
        set_layer(d, 0);
        start_phase(d, Phase::perceive, sc.perception_time);
        break;
      case Phase::perceive: perceive_and_plan(d); break;
      case Phase::descend: start_phase(d, Phase::deliver, kDeliverSeconds); break;
      case Phase::deliver:
        finish_order(d);
        d.view.payload = 0;
        set_mass(d);
        start_phase(d, Phase::climb, d.view.altitude / sc.drone.climb_rate);
        break;
      case Phase::climb:
        if (layer_taken_here(d, static_cast<std::size_t>(d.layer))) { d.phase_until = now + 1.0; break; }
        head_home(d);
        start_phase(d, Phase::perceive, sc.perception_time);
        break;
      case Phase::land: {
        emit(EventType::returned, d.view.id, d.view.order, "", d.view.position);
        record_journey(d, d.return_from, d.view.position);
        if (d.order >= 0) orders[static_cast<std::size_t>(d.order)].m.energy_wh = d.energy_at_takeoff - d.view.battery_wh;
        d.order = -1;
        d.view.order.clear();
        d.view.altitude = 0;
        start_phase(d, Phase::charging, 0);
        break;
      }
      default: break;
    }
  }

  void drain(Drone& d) {
    double w = 0;
    switch (d.view.phase) {
      case Phase::takeoff: case Phase::climb: w = climb_power_w(mass(d), sc.drone.climb_rate); break;
      case Phase::perceive: case Phase::cruise: case Phase::deliver: case Phase::descend: case Phase::land: w = hover_power_w(mass(d)); break;
      case Phase::charging:
        if (!d.on_charger) return;  // waiting for a free charger
        d.view.battery_wh = std::min(sc.drone.battery_wh, d.view.battery_wh + sc.drone.charge_w * dt / 3600);
        if (d.view.battery_wh >= sc.drone.battery_wh) { emit(EventType::charged, d.view.id, "", "", d.view.position); start_phase(d, Phase::idle, 0); }
        return;
      default: return;
    }
    d.view.battery_wh -= w * dt / 3600;
    d.busy_time += dt;
    if (d.view.battery_wh <= 0) { d.view.battery_wh = 0; fail(d, "battery empty"); }
  }

  void move_obstacles() {
    for (Moving& m : moving) {
      if (m.def.speed <= 0) continue;
      const Vec2 target = m.def.route[m.next];
      Vec2 to = target - m.pos;
      double dist = to.norm();
      if (dist <= m.def.speed * dt) {
        m.pos = target;
        next_waypoint(m.def, m.next, m.direction);
        m.body->SetTransform(b2Vec2(static_cast<float>(m.pos.x()), static_cast<float>(m.pos.y())), 0);
        m.body->SetLinearVelocity(b2Vec2(0, 0));
        m.vel = {0, 0};
        continue;
      }
      const Vec2 v = to / dist * m.def.speed;
      m.vel = v;
      m.pos += v * dt;
      m.body->SetLinearVelocity(b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())));
    }
  }

  // Blocks (add) or frees the cells under the polygon's hull in the true world.
  // An obstacle never appears on top of a flying drone: an addition that
  // would cover one (with its clearance, below the obstacle's height) waits
  // until the drones have moved on, and is applied then.
  bool area_has_drone(const planner::Polygon& area) const {
    const std::vector<planner::Cell> cells = truth.cells_under_hull(area.points);
    if (cells.empty()) return false;
    int x0 = cells[0].x, x1 = x0, y0 = cells[0].y, y1 = y0;
    for (const planner::Cell& c : cells) { x0 = std::min(x0, c.x); x1 = std::max(x1, c.x); y0 = std::min(y0, c.y); y1 = std::max(y1, c.y); }
    const double p = truth.cell_size(), m = sc.drone.radius + sc.clearance;
    for (const Drone& d : drones) {
      if (!d.body->IsEnabled() || d.view.altitude >= area.height_m) continue;
      const Vec2 q = d.view.position;
      if (q.x() < x0 * p - m || q.x() > (x1 + 1) * p + m || q.y() < y0 * p - m || q.y() > (y1 + 1) * p + m) continue;
      for (const planner::Cell& c : cells) {
        const double dx = std::max({c.x * p - q.x(), 0.0, q.x() - (c.x + 1) * p}), dy = std::max({c.y * p - q.y(), 0.0, q.y() - (c.y + 1) * p});
        if (dx * dx + dy * dy < m * m) return true;
      }
    }
    return false;
  }
  void apply_deferred_additions() {
    for (std::size_t k = 0; k < deferred.size();) {
      if (area_has_drone(deferred[k].first)) { ++k; continue; }
      const auto [area, by] = deferred[k];
      deferred.erase(deferred.begin() + static_cast<std::ptrdiff_t>(k));
      change_area(area, true, by);
    }
  }
  void change_area(const planner::Polygon& area, bool add, const std::string& by) {
    if (add && area_has_drone(area)) {
      deferred.emplace_back(area, by);
      return;
    }
    for (const planner::Cell& c : truth.cells_under_hull(area.points)) truth.set(c.x, c.y, add, area.height_m);
    build_statics();
    global.clear();
    ++map_version;
    emit(add ? EventType::obstacle_added : EventType::obstacle_removed, -1, "", by, area.points.front());
  }

  // Drones of a closed base that are away go home to the nearest open base.
  void rehome_from(std::size_t closed) {
    for (Drone& d : drones) {
      if (static_cast<std::size_t>(d.view.base) != closed) continue;
      const Phase ph = d.view.phase;
      if (ph == Phase::idle || ph == Phase::charging || ph == Phase::failed || ph == Phase::land) continue;
      int best = -1;
      for (std::size_t b = 0; b < sc.bases.size(); ++b)
        if (base_open[b] && (best < 0 || (sc.bases[b].position - d.view.position).norm() < (sc.bases[static_cast<std::size_t>(best)].position - d.view.position).norm()))
          best = static_cast<int>(b);
      if (best < 0) continue;  // every base closed: it keeps its own
      d.view.base = best;
      if (!d.outbound) d.goal = sc.bases[static_cast<std::size_t>(best)].position;
      emit(EventType::replanned, d.view.id, d.view.order, "home base closed: going to " + sc.bases[static_cast<std::size_t>(best)].name, d.view.position);
    }
  }

  void apply_timed_events() {
    while (next_timed < timed_order.size() && sc.events[timed_order[next_timed]].time <= now) {
      const TimedEventDef& e = sc.events[timed_order[next_timed++]];
      switch (e.kind) {
        case TimedEventKind::add_obstacle:
        case TimedEventKind::remove_obstacle:
          change_area(e.polygon, e.kind == TimedEventKind::add_obstacle, "");
          break;
        case TimedEventKind::add_order: {
          Order o(e.order);
          o.def.release = std::max(o.def.release, now);
          orders.push_back(o);
          queue_order(orders.size() - 1);
          break;
        }
        case TimedEventKind::close_base:
        case TimedEventKind::open_base: {
          const auto b = static_cast<std::size_t>(e.base);
          base_open[b] = e.kind == TimedEventKind::open_base;
          emit(base_open[b] ? EventType::base_opened : EventType::base_closed, -1, "", sc.bases[b].name, sc.bases[b].position);
          if (!base_open[b]) rehome_from(b);
          break;
        }
        case TimedEventKind::fail_drone:
          if (e.drone >= 0 && static_cast<std::size_t>(e.drone) < drones.size() && drones[static_cast<std::size_t>(e.drone)].view.phase != Phase::failed) {
            fail(drones[static_cast<std::size_t>(e.drone)], "failed by a scenario event");
            ++injected_failures;
          }
          break;
      }
    }
  }

  // Each base charges at most `chargers` drones at once; the others wait in
  // id order. A drone leaving the charging phase frees its charger.
  void assign_chargers() {
    std::vector<int> used(sc.bases.size(), 0);
    for (Drone& d : drones) {
      if (d.view.phase != Phase::charging) d.on_charger = false;
      if (d.on_charger) ++used[static_cast<std::size_t>(d.view.base)];
    }
    for (Drone& d : drones)
      if (d.view.phase == Phase::charging && !d.on_charger && used[static_cast<std::size_t>(d.view.base)] < sc.bases[static_cast<std::size_t>(d.view.base)].chargers) {
        d.on_charger = true;
        ++used[static_cast<std::size_t>(d.view.base)];
      }
  }

  void check_separation() {
    // Drones in the air on the same layer closer than twice their radius plus the clearance.
    const double min_sep = 2 * sc.drone.radius + sc.clearance;
    std::vector<std::pair<int, int>> close_now;
    for (const Drone& a : drones) {
      if (!a.body->IsEnabled()) continue;
      near(a.view.position, min_sep, [&](const Drone& b) {
        if (b.view.id <= a.view.id || !b.body->IsEnabled() || a.layer != b.layer) return;
        if ((a.view.position - b.view.position).norm() < min_sep) close_now.emplace_back(a.view.id, b.view.id);
      });
    }
    std::sort(close_now.begin(), close_now.end());
    for (auto [i, j] : close_now)
      if (!std::binary_search(separated.begin(), separated.end(), std::make_pair(i, j))) {
        ++separation_losses;
        const Drone& a = drones[static_cast<std::size_t>(i)];
        emit(EventType::separation_lost, i, a.view.order, "with drone " + std::to_string(j), a.view.position);
      }
    separated = std::move(close_now);
  }

  void step() {
    events.clear();
    // Events of changes made between steps (change_area) open this step's list.
    events.swap(between_steps);
    apply_timed_events();
    apply_deferred_additions();
    rebuild_hash();
    release_orders();
    update_pads();
    // The dispatcher runs once a simulated second: an order waits at most 1 s.
    if (step_count % static_cast<std::uint64_t>(std::max(1.0, std::round(sc.step_hz))) == 0) dispatch();
    move_obstacles();
    // The look-ahead checks run every 0.25 s, staggered by drone id.
    const auto check_every = static_cast<std::uint64_t>(std::max(1.0, std::round(0.1 * sc.step_hz)));
    const bool anything_moves = !moving.empty() || drones.size() > 1;
    for (Drone& d : drones) {
      const bool check = anything_moves && (step_count + static_cast<std::uint64_t>(d.view.id)) % check_every == 0;
      if (d.view.phase == Phase::cruise && d.holding_for_pad && check && hover_threatened(d) && evade(d)) {
        // Hovering for the pad, it is a hovering drone: out of a mover's way.
        d.holding_for_pad = false;
      } else if (d.view.phase == Phase::cruise && !d.evading && check && threatened(d)) {
        d.body->SetLinearVelocity(b2Vec2(0, 0));
        emit(EventType::replanned, d.view.id, d.view.order, "moving obstacle ahead", d.view.position);
        // Replanned at once, unless the last few plans met the same threat
        // straight away (the planner keeps the drone's surroundings open, so
        // it can plan through a mover close by): then it hovers and looks later.
        d.ahead_streak = now - d.last_ahead < 0.5 ? d.ahead_streak + 1 : 1;
        d.last_ahead = now;
        start_phase(d, Phase::perceive, d.ahead_streak >= 3 ? wait_seconds(d) : 0.0);
        d.body->SetEnabled(true);
      } else if (d.view.phase == Phase::cruise) {
        // Re-checked every step while giving way, so that it goes on as soon as it may.
        if (check || std::isfinite(d.speed_cap)) give_way(d);
        if (d.speed_cap > 0) d.held_since = -1;
        else if (d.held_since < 0) d.held_since = now;
        // Stopped for others for long: they may be waiting for it in turn
        // (each in the other's way). It steps aside and plans afresh.
        if (d.held_since >= 0 && now - d.held_since > kMaxHoldSeconds && evade(d, "evading: held up by traffic")) {
          d.held_since = -1;
          continue;
        }
        fly(d);
      } else if (d.view.phase == Phase::perceive && d.body->IsEnabled() && check && hover_threatened(d) && evade(d)) {
        // moved out of the way; it perceives again where it stops
      }
      else if (d.view.phase != Phase::idle && d.view.phase != Phase::charging && d.view.phase != Phase::failed && now + 1e-9 >= d.phase_until)
        timed_phase_done(d);
    }
    // Flight is velocity-controlled and contacts are events to count, not to
    // resolve precisely: few solver iterations suffice.
    world.Step(static_cast<float>(dt), 4, 2);
    now = static_cast<double>(++step_count) * dt;
    for (auto [a, b] : contacts.begun) {
      ++collisions;
      emit(EventType::collision, a, drones[static_cast<std::size_t>(a)].view.order, b >= 0 ? "with drone " + std::to_string(b) : "with an obstacle",
           drones[static_cast<std::size_t>(a)].view.position);
    }
    contacts.begun.clear();
    for (Drone& d : drones) {
      if (d.body->IsEnabled()) {
        const b2Vec2 p = d.body->GetPosition(), v = d.body->GetLinearVelocity();
        const Vec2 np(p.x, p.y);
        d.flown += (np - d.view.position).norm();
        d.view.position = np;
        d.view.velocity = {v.x, v.y};
        if (v.x != 0 || v.y != 0) d.view.heading_deg = planner::heading_deg({0, 0}, {v.x, v.y});
      } else {
        d.view.velocity = {0, 0};
      }
      d.view.next_waypoint = d.view.phase == Phase::cruise ? d.legs[d.leg] : d.view.position;
      d.view.returning = d.order >= 0 && !d.outbound;
      drain(d);
    }
    assign_chargers();
    rebuild_hash();
    check_separation();
    for (std::size_t i = 0; i < drones.size(); ++i) views[i] = drones[i].view;
  }

  bool finished() const {
    if (now >= sc.end_time) return true;
    for (const Order& o : orders)
      if (o.state == OrderState::waiting || o.state == OrderState::assigned) return false;
    if (next_timed < timed_order.size()) return false;
    for (const Drone& d : drones)
      if (d.view.phase != Phase::idle && d.view.phase != Phase::charging && d.view.phase != Phase::failed) return false;
    return true;
  }
};

World::World(const ScenarioDef& scenario) : impl_(std::make_unique<Impl>(scenario)) {
  for (std::size_t i = 0; i < impl_->drones.size(); ++i) impl_->views[i] = impl_->drones[i].view;
}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::step() { impl_->step(); }
std::span<const Event> World::step_events() const { return impl_->events; }
double World::time() const { return impl_->now; }
std::uint64_t World::steps() const { return impl_->step_count; }
bool World::finished() const { return impl_->finished(); }
std::span<const DroneView> World::drones() const { return impl_->views; }
std::vector<ObstacleView> World::obstacles() const {
  std::vector<ObstacleView> out;
  out.reserve(impl_->moving.size());
  int id = 0;
  for (const Moving& m : impl_->moving)
    out.push_back({id++, m.def.name, m.pos, m.vel, m.def.width, m.def.depth, m.def.height});
  return out;
}
const planner::Grid& World::map() const { return impl_->truth; }
std::span<const planner::Polygon> World::static_obstacles() const { return impl_->static_rects; }
std::uint64_t World::map_version() const { return impl_->map_version; }

SubmitResult World::change_area(const planner::Polygon& area, bool add, const std::string& by) {
  if (area.points.empty()) return {false, "the polygon has no points"};
  for (const Vec2& v : area.points)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) return {false, "a polygon point is not finite"};
  if (add && !(area.height_m > 0)) return {false, "the obstacle height must be > 0 m"};
  if (impl_->truth.cells_under_hull(area.points).empty()) return {false, "the polygon covers no cell of the map"};
  // The change's event belongs to the next step's list (callers read events after a step).
  std::vector<Event> step_list;
  step_list.swap(impl_->events);
  impl_->change_area(area, add, by);
  impl_->between_steps.insert(impl_->between_steps.end(), impl_->events.begin(), impl_->events.end());
  impl_->events.swap(step_list);
  return {true, ""};
}

DronePlan World::plan(int drone) const {
  const Drone& d = impl_->drones.at(static_cast<std::size_t>(drone));
  DronePlan p;
  p.planner_us = d.plan_us;
  p.version = d.plan_version;
  if (d.view.phase == Phase::cruise) p.leg.assign(d.legs.begin(), d.legs.end());
  p.stops = d.stops;
  p.goal = d.goal;
  p.to_goal = d.final_leg;
  return p;
}
const ScenarioDef& World::scenario() const { return impl_->sc; }

SubmitResult World::submit(const OrderDef& order) {
  for (const Order& o : impl_->orders)
    if (o.def.id == order.id) return {false, "duplicate order id '" + order.id + "'"};
  if (auto why = impl_->reject_reason(order)) return {false, *why};
  Order o(order);
  o.def.release = std::max(order.release, impl_->now);
  impl_->orders.push_back(o);
  impl_->queue_order(impl_->orders.size() - 1);
  return {true, ""};
}

std::uint64_t World::state_hash() const {
  // FNV-1a over the bytes of what defines the state.
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (const Drone& d : impl_->drones) {
    const double v[5] = {d.view.position.x(), d.view.position.y(), d.view.altitude, d.view.battery_wh, d.view.payload};
    mix(v, sizeof v);
    const int ph = static_cast<int>(d.view.phase);
    mix(&ph, sizeof ph);
  }
  for (const Moving& m : impl_->moving) mix(m.pos.data(), 2 * sizeof(double));
  return h;
}

Metrics World::metrics() const {
  const Impl& w = *impl_;
  Metrics m;
  m.sim_time = w.now;
  m.layer_choices = w.layer_choices;
  m.steps = w.step_count;
  m.collisions = w.collisions;
  m.separation_losses = w.separation_losses;
  m.failures = w.failures;
  m.injected_failures = w.injected_failures;
  int on_time = 0;
  double ratio_sum = 0;
  for (const Order& o : w.orders) {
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
  m.deliveries_per_hour = w.now > 0 ? m.delivered * 3600.0 / w.now : 0.0;
  double busy = 0;
  for (const Drone& d : w.drones) busy += d.busy_time;
  m.utilisation = w.now > 0 && !w.drones.empty() ? busy / (w.now * static_cast<double>(w.drones.size())) : 0.0;
  m.replans_by_reason = w.replans_by_reason;
  m.journeys = w.journeys;
  m.planner_calls = w.planner_us.size();
  m.planner_us_p50 = percentile(w.planner_us, 0.5);
  m.planner_us_p99 = percentile(w.planner_us, 0.99);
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
