#include "autodrone/sim/scenario.hpp"

#include "map_image.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

namespace autodrone::sim {
namespace {

// A YAML node with its field path, for errors that say where and what.
struct Field {
  YAML::Node node;
  std::string path;
  const std::string* source;

  [[noreturn]] void fail(const std::string& reason) const {
    const YAML::Mark m = node.Mark();
    std::ostringstream os;
    os << *source;
    if (m.line >= 0) os << ":" << m.line + 1 << ":" << m.column + 1;
    os << ": " << (path.empty() ? "(top level)" : path) << ": " << reason;
    throw ScenarioError(os.str());
  }
  bool has(const char* key) const { return node.IsMap() && node[key]; }
  Field operator[](const char* key) const {
    return {node[key], path.empty() ? key : path + "." + key, source};
  }
  Field at(std::size_t i) const { return {node[i], path + "[" + std::to_string(i) + "]", source}; }
  std::size_t size() const { return node.size(); }

  void expect_map(std::initializer_list<const char*> keys) const {
    if (!node.IsMap()) fail("expected a mapping");
    std::set<std::string> allowed(keys.begin(), keys.end());
    for (const auto& kv : node) {
      // A key that is a list or a mapping (found by fuzz-scenario) is not a field name.
      if (!kv.first.IsScalar()) Field{kv.first, path, source}.fail("a field name must be a plain word, not a list or a mapping");
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const char* a : keys) list += std::string(list.empty() ? "" : ", ") + a;
        Field{kv.first, path.empty() ? k : path + "." + k, source}.fail("unknown field (expected one of: " + list + ")");
      }
    }
  }
  void expect_seq() const {
    if (!node.IsSequence()) fail("expected a list");
  }
  double number(double lo = -1e300, double hi = 1e300) const {
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + (node.IsScalar() ? node.Scalar() : std::string("a collection")) + "'");
    }
    if (!std::isfinite(v)) fail("must be finite");
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "must be in [" << lo << ", " << hi << "], got " << v;
      fail(os.str());
    }
    return v;
  }
  double number_or(const char* key, double fallback, double lo = -1e300, double hi = 1e300) const {
    return has(key) ? (*this)[key].number(lo, hi) : fallback;
  }
  int integer(int lo, int hi) const {
    const double v = number(lo, hi);
    if (v != std::floor(v)) fail("expected a whole number");
    return static_cast<int>(v);
  }
  std::string text() const {
    if (!node.IsScalar()) fail("expected text");
    return node.Scalar();
  }
  bool boolean() const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail("expected true or false");
    }
  }
  Vec2 point() const {
    if (!node.IsSequence() || node.size() != 2) fail("expected a point [x, y] in metres");
    return {at(0).number(), at(1).number()};
  }
  /// [x, y] or [x, y, z] (z: altitude, m, >= 0; 0 when left out).
  Vec2 point_at_altitude(double& z) const {
    if (!node.IsSequence() || (node.size() != 2 && node.size() != 3)) fail("expected a point [x, y] or [x, y, z] in metres");
    z = node.size() == 3 ? at(2).number(0.0, 10000.0) : 0.0;
    return {at(0).number(), at(1).number()};
  }
};

// A point on a building must be at or above its roof (a rooftop pad); one on
// the ground must not be under one.
void check_not_under_a_roof(const Field& f, const Vec2& p, double z, const planner::Grid& map) {
  const double c = map.cell_size();
  const int cx = std::min(static_cast<int>(p.x() / c), map.width() - 1), cy = std::min(static_cast<int>(p.y() / c), map.height() - 1);
  if (!map.blocked(cx, cy) || map.obstacle_height(cx, cy) <= z) return;
  const double roof = map.obstacle_height(cx, cy);
  std::ostringstream os;
  os << "is inside an obstacle";
  if (roof < 1e8) os << " (its roof is at " << roof << " m: give the altitude, [x, y, z] with z >= " << roof << ")";
  else os << " (taller than any altitude)";
  f.fail(os.str());
}

void check_inside(const Field& f, const Vec2& p, const planner::Grid& map) {
  if (p.x() < 0 || p.y() < 0 || p.x() > map.width_m() || p.y() > map.height_m()) {
    std::ostringstream os;
    os << "point (" << p.x() << ", " << p.y() << ") is outside the map [0, " << map.width_m() << "] x [0, " << map.height_m() << "]";
    f.fail(os.str());
  }
}

planner::Polygon read_polygon(const Field& f) {
  f.expect_map({"points", "height", "box"});
  planner::Polygon poly;
  if (f.has("box")) {  // [x0, y0, x1, y1]
    const Field b = f["box"];
    if (!b.node.IsSequence() || b.size() != 4) b.fail("expected [x0, y0, x1, y1] in metres");
    const double x0 = b.at(0).number(), y0 = b.at(1).number(), x1 = b.at(2).number(), y1 = b.at(3).number();
    if (x1 <= x0 || y1 <= y0) b.fail("needs x0 < x1 and y0 < y1");
    poly.points = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  } else {
    const Field pts = f["points"];
    if (!pts.node) f.fail("needs points: [[x, y], ...] or box: [x0, y0, x1, y1]");
    pts.expect_seq();
    if (pts.size() < 3) pts.fail("a polygon needs at least 3 points");
    for (std::size_t i = 0; i < pts.size(); ++i) poly.points.push_back(pts.at(i).point());
  }
  poly.height_m = f.number_or("height", 1e9, 0.0);
  return poly;
}

OrderDef read_order(const Field& f, const planner::Grid& map) {
  f.expect_map({"id", "to", "payload", "release", "deadline", "priority"});
  OrderDef o;
  if (!f.has("id")) f.fail("an order needs an id");
  o.id = f["id"].text();
  if (!f.has("to")) f.fail("an order needs to: [x, y] or [x, y, z]");
  o.destination = f["to"].point_at_altitude(o.altitude);
  check_inside(f["to"], o.destination, map);
  if (o.altitude > 0) check_not_under_a_roof(f["to"], o.destination, o.altitude, map);
  o.payload = f.number_or("payload", 0.5, 0.0, 1000.0);
  o.release = f.number_or("release", 0.0, 0.0);
  if (f.has("deadline")) o.deadline = f["deadline"].number(0.0);
  if (o.deadline && *o.deadline < o.release) f["deadline"].fail("is before the release time");
  o.priority = f.has("priority") ? f["priority"].integer(-1000, 1000) : 0;
  return o;
}

// One reader per top-level key; each fills its part of the scenario and
// reports errors as "file:line:column: field: reason".

void read_map(const Field& top, ScenarioDef& s, const std::string& source, const std::filesystem::path& base_dir) {
  if (!top.has("world")) top.fail("needs world: {width, height, cell}");
  const Field world = top["world"];
  world.expect_map({"width", "height", "cell"});
  const double cell = world.number_or("cell", 1.0, 1e-3, 1e4);
  const Field map = top["map"];
  if (!map.node) top.fail("needs map: with rows, movingai, or polygons");
  map.expect_map({"rows", "movingai", "png", "threshold", "polygons", "height"});
  const double default_height = map.number_or("height", 1e9, 0.0);
  try {
    if (map.has("png")) {
      const std::filesystem::path file = base_dir / map["png"].text();
      const double threshold = map.number_or("threshold", 0.5, 0.0, 1.0);
      std::ifstream in(file, std::ios::binary);
      if (!in) map["png"].fail(file.string() + ": cannot read the image (no such file, or it cannot be opened)");
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      s.map = grid_from_image(bytes, file.string(), cell, threshold, default_height);
    } else if (map.has("movingai")) {
      s.map = planner::Grid::from_movingai(base_dir / map["movingai"].text(), cell, default_height);
    } else if (map.has("rows")) {
      s.map = planner::Grid::parse_ascii(map["rows"].text(), source + " map.rows", cell, default_height);
    } else {
      if (!world.has("width") || !world.has("height")) world.fail("needs width and height when the map is polygons");
      s.map = planner::Grid::from_polygons(world["width"].number(1e-3), world["height"].number(1e-3), cell, {});
    }
  } catch (const planner::MapError& e) {
    map.fail(e.what());
  }
  if (map.has("polygons")) {
    const Field polys = map["polygons"];
    polys.expect_seq();
    for (std::size_t i = 0; i < polys.size(); ++i) s.map.add_polygon(read_polygon(polys.at(i)));
  }
}

void read_bases(const Field& top, ScenarioDef& s) {
  if (!top.has("bases")) top.fail("needs bases: [{name, position, drones}]");
  const Field bases = top["bases"];
  bases.expect_seq();
  if (bases.size() == 0) bases.fail("needs at least one base");
  for (std::size_t i = 0; i < bases.size(); ++i) {
    const Field b = bases.at(i);
    b.expect_map({"name", "position", "drones", "chargers"});
    BaseDef base;
    base.name = b.has("name") ? b["name"].text() : "base" + std::to_string(i);
    if (!b.has("position")) b.fail("needs position: [x, y] or [x, y, z]");
    base.position = b["position"].point_at_altitude(base.altitude);
    check_inside(b["position"], base.position, s.map);
    check_not_under_a_roof(b["position"], base.position, base.altitude, s.map);
    base.drones = b.has("drones") ? b["drones"].integer(0, 100000) : 1;
    base.chargers = b.has("chargers") ? b["chargers"].integer(0, 100000) : base.drones;
    s.bases.push_back(base);
  }
}

void read_drone(const Field& d, DroneDef& dd) {
  d.expect_map({"cruise_speed", "acceleration", "climb_rate", "descent_rate", "yaw_rate", "radius", "empty_mass", "max_payload",
                "battery_wh", "reserve", "charge_w"});
  dd.cruise_speed = d.number_or("cruise_speed", dd.cruise_speed, 0.1, 100);
  dd.acceleration = d.number_or("acceleration", dd.acceleration, 0.1, 100);
  dd.climb_rate = d.number_or("climb_rate", dd.climb_rate, 0.1, 50);
  dd.descent_rate = d.number_or("descent_rate", dd.descent_rate, 0.1, 50);
  dd.yaw_rate = d.number_or("yaw_rate", dd.yaw_rate, 1, 3600);
  dd.radius = d.number_or("radius", dd.radius, 0.05, 10);
  dd.empty_mass = d.number_or("empty_mass", dd.empty_mass, 0.1, 1000);
  dd.max_payload = d.number_or("max_payload", dd.max_payload, 0.0, 1000);
  dd.battery_wh = d.number_or("battery_wh", dd.battery_wh, 1, 1e6);
  dd.reserve = d.number_or("reserve", dd.reserve, 0.0, 0.9);
  dd.charge_w = d.number_or("charge_w", dd.charge_w, 1, 1e6);
}

void read_perception(const Field& p, ScenarioDef& s) {
  const double cell = s.map.cell_size();
  p.expect_map({"radius", "time", "cell"});
  s.perception_radius = p.number_or("radius", s.perception_radius, 2 * cell, 1e6);
  s.perception_time = p.number_or("time", s.perception_time, 0.0, 3600);
  if (p.has("cell")) {
    s.perception_cell = p["cell"].number(1e-3, cell);
    const double k = cell / s.perception_cell;
    if (std::abs(k - std::round(k)) > 1e-9) p["cell"].fail("must divide the map's cell size evenly");
  }
}

std::vector<double> read_layers(const Field& l) {
  l.expect_seq();
  if (l.size() == 0 || l.size() > 8) l.fail("needs 1 to 8 altitudes");
  std::vector<double> layers;
  for (std::size_t i = 0; i < l.size(); ++i) {
    layers.push_back(l.at(i).number(1, 10000));
    if (i > 0 && layers[i] <= layers[i - 1]) l.at(i).fail("altitudes must increase");
  }
  return layers;
}

LayerChoice read_layer_choice(const Field& f) {
  const std::string c = f.text();
  if (c == "fewest_cells") return LayerChoice::fewest_cells;
  if (c == "shortest") return LayerChoice::shortest;
  if (c == "planes") return LayerChoice::planes;
  f.fail("expected fewest_cells, shortest or planes");
}

// planes: {max_angle_deg, step_deg, floor, ceiling}; the airspace defaults to the layers' span.
void read_planes(const Field& f, ScenarioDef& s) {
  f.expect_map({"max_angle_deg", "step_deg", "floor", "ceiling"});
  PlanesDef& p = s.planes;
  p.max_angle_deg = f.number_or("max_angle_deg", p.max_angle_deg, 0.0, 60.0);
  p.step_deg = f.number_or("step_deg", p.step_deg, 0.1, 60.0);
  if (f.has("max_angle_deg") && p.step_deg > p.max_angle_deg && p.max_angle_deg > 0) f["step_deg"].fail("is larger than max_angle_deg");
  p.floor = f.number_or("floor", -1, 1.0, 10000.0);
  p.ceiling = f.number_or("ceiling", -1, 1.0, 10000.0);
}

// After the layers, the planes and the points are all read: the airspace
// resolved, and every point below the highest altitude a drone flies at.
void check_airspace(const Field& top, ScenarioDef& s) {
  PlanesDef& p = s.planes;
  if (p.floor < 0) p.floor = s.layers.front();
  if (p.ceiling < 0) p.ceiling = std::max(s.layers.back(), p.floor);
  if (p.ceiling < p.floor) top["planes"]["ceiling"].fail("is below the floor");
  const double highest = s.layer_choice == LayerChoice::planes ? std::max(p.ceiling, s.layers.back()) : s.layers.back();
  auto check = [&](const Field& f, double z) {
    if (z >= highest) {
      std::ostringstream os;
      os << "altitude " << z << " m is not below the highest cruise altitude, " << highest << " m";
      f.fail(os.str());
    }
  };
  for (std::size_t i = 0; i < s.bases.size(); ++i) check(top["bases"].at(i)["position"], s.bases[i].altitude);
  if (top.has("orders"))
    for (std::size_t i = 0; i < top["orders"].size(); ++i)
      if (top["orders"].at(i).has("to")) check(top["orders"].at(i)["to"], s.orders[i].altitude);
}

bool read_traffic(const Field& f) {
  const std::string t = f.text();
  if (t != "avoid" && t != "none") f.fail("expected avoid or none");
  return t == "avoid";
}

// memory: drone | fleet, or {share: drone | fleet, forget_after: s}.
void read_memory(const Field& f, ScenarioDef& s) {
  auto share = [&](const Field& g) {
    const std::string m = g.text();
    if (m != "drone" && m != "fleet") g.fail("expected drone or fleet");
    s.fleet_memory = m == "fleet";
  };
  if (!f.node.IsMap()) { share(f); return; }
  f.expect_map({"share", "forget_after"});
  if (f.has("share")) share(f["share"]);
  if (f.has("forget_after")) s.memory_forget_after = f["forget_after"].number(1);
}

// Order ids are unique across orders: and events' add_order.
using OrderIds = std::set<std::string>;
OrderDef unique(const Field& f, OrderDef o, OrderIds& ids) {
  if (!ids.insert(o.id).second) f.fail("duplicate order id '" + o.id + "'");
  return o;
}

void read_orders(const Field& orders, ScenarioDef& s, OrderIds& ids) {
  orders.expect_seq();
  for (std::size_t i = 0; i < orders.size(); ++i) s.orders.push_back(unique(orders.at(i), read_order(orders.at(i), s.map), ids));
}

OrderStreamDef read_order_stream(const Field& g) {
  g.expect_map({"count", "rate_per_hour", "start", "payload", "deadline_after"});
  OrderStreamDef o;
  o.count = g.has("count") ? g["count"].integer(0, 10000000) : 0;
  o.rate_per_hour = g.number_or("rate_per_hour", 60, 1e-3, 1e9);
  o.start = g.number_or("start", 0, 0);
  if (g.has("payload")) {
    const Field p = g["payload"];
    if (!p.node.IsSequence() || p.size() != 2) p.fail("expected [min, max] in kg");
    o.payload_min = p.at(0).number(0, 1000);
    o.payload_max = p.at(1).number(o.payload_min, 1000);
  }
  if (g.has("deadline_after")) o.deadline_after = g["deadline_after"].number(1);
  return o;
}

void read_moving_obstacles(const Field& mo, ScenarioDef& s) {
  mo.expect_seq();
  for (std::size_t i = 0; i < mo.size(); ++i) {
    const Field f = mo.at(i);
    f.expect_map({"name", "size", "height", "route", "speed", "loop"});
    MovingObstacleDef m;
    m.name = f.has("name") ? f["name"].text() : "moving" + std::to_string(i);
    if (f.has("size")) {
      const Vec2 sz = f["size"].point();
      if (sz.x() <= 0 || sz.y() <= 0) f["size"].fail("must be positive");
      if (sz.x() > s.map.width_m() || sz.y() > s.map.height_m()) {
        std::ostringstream why;
        why << "must fit in the map (" << s.map.width_m() << " x " << s.map.height_m() << " m)";
        f["size"].fail(why.str());
      }
      m.width = sz.x();
      m.depth = sz.y();
    }
    m.height = f.number_or("height", 1e9, 0.0);
    const Field r = f["route"];
    if (!r.node) f.fail("needs route: [[x, y], ...] with at least 2 points");
    r.expect_seq();
    if (r.size() < 2) r.fail("needs at least 2 points");
    for (std::size_t k = 0; k < r.size(); ++k) {
      m.route.push_back(r.at(k).point());
      check_inside(r.at(k), m.route.back(), s.map);
    }
    m.speed = f.number_or("speed", 1.0, 0.0, 1000);
    if (m.speed > 0.2 * s.drone.cruise_speed)
      f["speed"].fail("a slowly moving obstacle may move at most a fifth of the drones' cruise speed");
    m.loop = f.has("loop") && f["loop"].boolean();
    s.moving.push_back(m);
  }
}

void read_events(const Field& ev, ScenarioDef& s, OrderIds& ids) {
  ev.expect_seq();
  for (std::size_t i = 0; i < ev.size(); ++i) {
    const Field f = ev.at(i);
    f.expect_map({"time", "add_obstacle", "remove_obstacle", "add_order", "fail_drone", "close_base", "open_base"});
    TimedEventDef e;
    if (!f.has("time")) f.fail("needs time (s)");
    e.time = f["time"].number(0);
    int kinds = 0;
    if (f.has("add_obstacle")) { e.kind = TimedEventKind::add_obstacle; e.polygon = read_polygon(f["add_obstacle"]); ++kinds; }
    if (f.has("remove_obstacle")) { e.kind = TimedEventKind::remove_obstacle; e.polygon = read_polygon(f["remove_obstacle"]); ++kinds; }
    if (f.has("add_order")) { e.kind = TimedEventKind::add_order; e.order = unique(f["add_order"], read_order(f["add_order"], s.map), ids); ++kinds; }
    if (f.has("fail_drone")) { e.kind = TimedEventKind::fail_drone; e.drone = f["fail_drone"].integer(0, 10000000); ++kinds; }
    for (const char* key : {"close_base", "open_base"}) {
      if (!f.has(key)) continue;
      e.kind = std::string(key) == "close_base" ? TimedEventKind::close_base : TimedEventKind::open_base;
      const std::string name = f[key].text();
      e.base = -1;
      for (std::size_t b = 0; b < s.bases.size(); ++b)
        if (s.bases[b].name == name) e.base = static_cast<int>(b);
      if (e.base < 0) f[key].fail("no base is named '" + name + "'");
      ++kinds;
    }
    if (kinds != 1) f.fail("needs exactly one of add_obstacle, remove_obstacle, add_order, fail_drone, close_base, open_base");
    s.events.push_back(e);
  }
}

ExpectDef read_expect(const Field& x) {
  x.expect_map({"all_delivered", "max_collisions", "max_separation_losses", "max_failures", "min_on_time_rate", "max_greedy_ratio", "min_delivered",
                "all_settled", "min_real_time_factor", "max_memory_mb"});
  ExpectDef e;
  e.all_delivered = x.has("all_delivered") && x["all_delivered"].boolean();
  if (x.has("max_collisions")) e.max_collisions = x["max_collisions"].integer(0, 1 << 30);
  if (x.has("max_separation_losses")) e.max_separation_losses = x["max_separation_losses"].integer(0, 1 << 30);
  if (x.has("max_failures")) e.max_failures = x["max_failures"].integer(0, 1 << 30);
  if (x.has("min_on_time_rate")) e.min_on_time_rate = x["min_on_time_rate"].number(0, 1);
  if (x.has("max_greedy_ratio")) e.max_greedy_ratio = x["max_greedy_ratio"].number(1);
  if (x.has("min_delivered")) e.min_delivered = x["min_delivered"].integer(0, 1 << 30);
  e.all_settled = x.has("all_settled") && x["all_settled"].boolean();
  if (x.has("min_real_time_factor")) e.min_real_time_factor = x["min_real_time_factor"].number(0);
  if (x.has("max_memory_mb")) e.max_memory_mb = x["max_memory_mb"].number(1);
  return e;
}

}  // namespace

namespace {
ScenarioDef parse_checked(const std::string& text, const std::string& source, const std::filesystem::path& base_dir);
}  // namespace

ScenarioDef parse_scenario(const std::string& text, const std::string& source, const std::filesystem::path& base_dir) {
  // Every yaml-cpp error that the field checks did not turn into a named one
  // still leaves as a ScenarioError naming the file, line and column.
  try {
    return parse_checked(text, source, base_dir);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source;
    if (!e.mark.is_null()) os << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    os << ": " << e.msg;
    throw ScenarioError(os.str());
  }
}

namespace {
ScenarioDef parse_checked(const std::string& text, const std::string& source, const std::filesystem::path& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream os;
    os << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": " << e.msg;
    throw ScenarioError(os.str());
  }
  const Field top{root, "", &source};
  top.expect_map({"name", "seed", "step_hz", "end_time", "world", "map", "bases", "drone", "perception", "layers", "layer_choice",
                  "planes", "clearance", "memory", "traffic", "vertical_separation", "orders", "order_stream", "moving_obstacles", "events", "expect"});
  ScenarioDef s;
  s.source = source;
  // The scalars, then the sections in the order they depend on each other
  // (the map before anything placed on it, the drone before the movers' speed).
  s.name = top.has("name") ? top["name"].text() : std::filesystem::path(source).stem().string();
  s.seed = top.has("seed") ? static_cast<std::uint64_t>(top["seed"].integer(0, 2147483647)) : 1;
  s.step_hz = top.number_or("step_hz", 50, 1, 1000);
  s.end_time = top.number_or("end_time", 3600, 1, 1e7);
  read_map(top, s, source, base_dir);
  read_bases(top, s);
  if (top.has("drone")) read_drone(top["drone"], s.drone);
  if (top.has("perception")) read_perception(top["perception"], s);
  if (top.has("layers")) s.layers = read_layers(top["layers"]);
  if (top.has("layer_choice")) s.layer_choice = read_layer_choice(top["layer_choice"]);
  if (top.has("planes")) read_planes(top["planes"], s);
  s.clearance = top.number_or("clearance", s.clearance, 0.0, 100);
  if (top.has("memory")) read_memory(top["memory"], s);
  if (top.has("traffic")) s.avoidance = read_traffic(top["traffic"]);
  s.vertical_separation = top.number_or("vertical_separation", s.vertical_separation, 0.0, 1000);
  OrderIds ids;
  if (top.has("orders")) read_orders(top["orders"], s, ids);
  if (top.has("order_stream")) s.order_stream = read_order_stream(top["order_stream"]);
  if (top.has("moving_obstacles")) read_moving_obstacles(top["moving_obstacles"], s);
  if (top.has("events")) read_events(top["events"], s, ids);
  if (top.has("expect")) s.expect = read_expect(top["expect"]);
  check_airspace(top, s);
  return s;
}
}  // namespace

ScenarioDef load_scenario(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string() + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), file.string(), file.parent_path());
}

}  // namespace autodrone::sim
