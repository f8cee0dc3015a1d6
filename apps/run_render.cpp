#include "run_render.hpp"

#include "autodrone/mcap/mcap.hpp"
#include "autodrone/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace autodrone::render {
namespace {

draw::Mark base_mark(double x, double y, const std::string& name) { return {draw::MarkKind::base, x, y, name}; }

std::runtime_error bad_line(const std::string& source, long line, const std::string& why) {
  return std::runtime_error(source + ":" + std::to_string(line) + ": " + why);
}

}  // namespace

draw::MapLayer map_layer(const planner::Grid& g) {
  draw::MapLayer m;
  m.width = g.width(), m.height = g.height(), m.cell_m = g.cell_size();
  m.heights.assign(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height), 0.f);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (g.blocked(x, y))
        m.heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(x)] =
            static_cast<float>(std::min(g.obstacle_height(x, y), 1e9));
  return m;
}

std::string figures_line(const nlohmann::json& r) {
  auto num = [&](const char* k) { return r.contains(k) && r[k].is_number() ? r[k].get<double>() : 0.0; };
  double energy = 0;
  int delivered = 0;
  if (r.contains("per_order") && r["per_order"].is_array())
    for (const nlohmann::json& o : r["per_order"])
      if (o.value("delivered", false) && o.contains("energy_wh") && o["energy_wh"].is_number()) energy += o["energy_wh"].get<double>(), ++delivered;
  char buf[320];
  std::snprintf(buf, sizeof buf, "delivered %.0f of %.0f, rejected %.0f, collisions %.0f, separation losses %.0f, failures %.0f; %.0f s simulated",
                num("delivered"), num("orders"), num("rejected"), num("collisions"), num("separation_losses"), num("failures"), num("sim_time_s"));
  std::string s = buf;
  if (delivered > 0) {
    std::snprintf(buf, sizeof buf, ", %.1f Wh a delivered order", energy / delivered);
    s += buf;
  }
  return s;
}

void detail::EventFolder::point(int drone, double x, double y, double z) {
  draw::Track& t = tracks[drone];
  t.drone = drone;
  const bool home = returning[drone];
  // A point's flag says how the piece arriving at it was flown: a repeat keeps the first.
  if (!t.points.empty() && std::abs(t.points.back().x - x) < 1e-6 && std::abs(t.points.back().y - y) < 1e-6) return;
  t.points.push_back({x, y, home});
  altitudes[drone].push_back(z);
}

void detail::EventFolder::event(const std::string& type, int drone, double x, double y, double z) {
  using draw::MarkKind;
  if (type == "stop_reached") marks.push_back({MarkKind::stop, x, y, {}});
  else if (type == "delivered") marks.push_back({MarkKind::delivery, x, y, {}});
  else if (type == "order_rejected") marks.push_back({MarkKind::rejection, x, y, {}});
  else if (type == "collision") marks.push_back({MarkKind::collision, x, y, {}});
  else if (type == "separation_lost") marks.push_back({MarkKind::separation_loss, x, y, {}});
  else if (type == "failure") marks.push_back({MarkKind::failure, x, y, {}});
  if (drone < 0 || type == "replanned") return;  // a replanned event's position is the leg's end, not the drone
  if (type == "order_assigned") returning[drone] = false;
  point(drone, x, y, z);
  if (type == "delivered" || type == "order_rejected") returning[drone] = true;
  if (type == "returned") returning[drone] = false;
}

RunTracer::RunTracer(const sim::World& world) : map_(map_layer(world.map())) {
  for (const sim::BaseDef& b : world.scenario().bases) bases_.push_back(base_mark(b.position.x(), b.position.y(), b.name));
}

void RunTracer::add(const sim::World& world, std::span<const sim::Event> events) {
  // The step's other events happen where the drone is now; a new leg starts
  // there and runs on, so the legs go after them.
  for (const sim::Event& e : events)
    if (e.type != sim::EventType::replanned) folder_.event(sim::to_string(e.type), e.drone, e.where.x(), e.where.y(), e.altitude);
  for (const sim::Event& e : events)
    if (e.type == sim::EventType::replanned && e.drone >= 0) {
      const sim::DronePlan plan = world.plan(e.drone);
      for (const planner::Vec2& w : plan.leg) folder_.point(e.drone, w.x(), w.y(), plan.altitude);
    }
}

draw::RunPicture RunTracer::picture(const sim::World& world, const std::string& figures) const {
  draw::RunPicture p;
  p.title = world.scenario().name;
  p.figures = figures;
  p.map = map_;
  for (const auto& [id, t] : folder_.tracks) p.tracks.push_back(t);
  p.marks = folder_.marks;
  p.marks.insert(p.marks.end(), bases_.begin(), bases_.end());
  for (const sim::ObstacleView& o : world.obstacles()) p.movers.push_back({o.position.x(), o.position.y(), o.width, o.depth});
  return p;
}

draw::RunPicture picture_from_events(const sim::ScenarioDef& scenario, std::istream& events, const std::string& source) {
  detail::EventFolder folder;
  std::string line;
  long n = 0;
  while (std::getline(events, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      throw bad_line(source, n, std::string("not JSON: ") + e.what());
    }
    for (const char* k : {"type", "drone", "x", "y"})
      if (!j.contains(k)) throw bad_line(source, n, std::string("an event needs \"") + k + "\"");
    if (!j["type"].is_string() || !j["drone"].is_number_integer() || !j["x"].is_number() || !j["y"].is_number())
      throw bad_line(source, n, "an event's type is a string, its drone an integer, x and y numbers");
    folder.event(j["type"].get<std::string>(), j["drone"].get<int>(), j["x"].get<double>(), j["y"].get<double>(),
                 j.contains("z") && j["z"].is_number() ? j["z"].get<double>() : 0.0);
  }
  // Legs between two event positions are straight unless they would cross
  // the static map at the drone's altitude: then the shortest path there,
  // planned on a crop of the map round the two points (legs are short: a
  // perception window at most), so a long run draws in seconds.
  std::map<long, planner::Grid> layers;  // the map at each altitude, by cm
  draw::RunPicture p;
  p.title = scenario.name;
  p.map = map_layer(scenario.map);
  for (auto& [id, t] : folder.tracks) {
    const std::vector<double>& z = folder.altitudes[id];
    draw::Track out{id, {}};
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      if (i > 0) {
        const draw::TrackPoint a = t.points[i - 1], b = t.points[i];
        const long key = std::lround(std::max(z[i - 1], z[i]) * 100);  // legs are flown at the higher one
        auto it = layers.find(key);
        if (it == layers.end()) it = layers.emplace(key, scenario.map.at_altitude(static_cast<double>(key) / 100)).first;
        const planner::Grid& g = it->second;
        const double c = g.cell_size(), margin = std::max(20 * c, 0.5 * std::hypot(b.x - a.x, b.y - a.y));
        const int x0 = std::max(0, static_cast<int>(std::floor((std::min(a.x, b.x) - margin) / c)));
        const int y0 = std::max(0, static_cast<int>(std::floor((std::min(a.y, b.y) - margin) / c)));
        const int x1 = std::min(g.width(), static_cast<int>(std::ceil((std::max(a.x, b.x) + margin) / c)));
        const int y1 = std::min(g.height(), static_cast<int>(std::ceil((std::max(a.y, b.y) + margin) / c)));
        planner::Grid crop(std::max(1, x1 - x0), std::max(1, y1 - y0), c);
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x)
            if (g.blocked(x, y)) crop.set(x - x0, y - y0, true, g.obstacle_height(x, y));
        const planner::Vec2 shift(x0 * c, y0 * c);
        const planner::Vec2 chord[2] = {planner::Vec2(a.x, a.y) - shift, planner::Vec2(b.x, b.y) - shift};
        if (!planner::path_is_free(crop, chord, true)) {
          planner::Planner pl(crop);
          const planner::PlanResult r = pl.plan(chord[0], chord[1]);
          if (r.found())
            for (std::size_t k = 1; k + 1 < r.waypoints.size(); ++k)
              out.points.push_back({r.waypoints[k].x() + shift.x(), r.waypoints[k].y() + shift.y(), b.returning});
        }
      }
      out.points.push_back(t.points[i]);
    }
    p.tracks.push_back(std::move(out));
  }
  p.marks = std::move(folder.marks);
  for (const sim::BaseDef& b : scenario.bases) p.marks.push_back(base_mark(b.position.x(), b.position.y(), b.name));
  return p;
}

namespace {

// Folds the samples of a recording (JSON lines or MCAP) into a picture.
struct RecordingFolder {
  detail::EventFolder folder;
  draw::RunPicture p;
  bool have_world = false;
  std::map<int, draw::MoverBox> movers;

  static std::pair<double, double> xy(const nlohmann::json& pt) { return {pt.at("x").get<double>(), pt.at("y").get<double>()}; }

  void sample(const std::string& topic, const nlohmann::json& s) {
    if (topic == "autodrone/world") {
      draw::MapLayer m;
      m.width = s.at("width").get<int>(), m.height = s.at("height").get<int>(), m.cell_m = s.at("cell_size_m").get<double>();
      if (m.width < 1 || m.height < 1 || static_cast<long long>(m.width) * m.height > 400'000'000LL || !(m.cell_m > 0))
        throw std::runtime_error("the World sample's map size is not usable");
      m.heights.assign(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height), 0.f);
      for (const nlohmann::json& r : s.at("blocked")) {
        const std::size_t start = r.at("start").get<std::size_t>(), len = r.at("length").get<std::size_t>();
        if (start > m.heights.size() || len > m.heights.size() - start) throw std::runtime_error("a blocked run lies outside the map");
        std::fill_n(m.heights.begin() + static_cast<std::ptrdiff_t>(start), len, r.at("height_m").get<float>());
      }
      p.map = std::move(m);
      p.title = s.at("scenario").get<std::string>();
      p.marks.erase(std::remove_if(p.marks.begin(), p.marks.end(), [](const draw::Mark& k) { return k.kind == draw::MarkKind::base; }), p.marks.end());
      for (const nlohmann::json& b : s.at("bases")) {
        const auto [x, y] = xy(b.at("position"));
        p.marks.push_back(base_mark(x, y, b.at("name").get<std::string>()));
      }
      have_world = true;
    } else if (topic == "autodrone/drone_state") {
      const int id = s.at("id").get<int>();
      folder.returning[id] = s.at("returning").get<bool>();
      folder.point(id, s.at("x").get<double>(), s.at("y").get<double>(), s.at("z").get<double>());
    } else if (topic == "autodrone/event") {
      const std::string type = s.at("type").get<std::string>();
      const auto [x, y] = xy(s.at("where"));
      if (type == "stop_reached" || type == "delivered" || type == "order_rejected" || type == "collision" || type == "separation_lost" ||
          type == "failure")
        folder.event(type, -1, x, y, 0);  // marks only: the samples make the tracks
    } else if (topic == "autodrone/obstacle_state") {
      const auto [x, y] = xy(s.at("position"));
      movers[s.at("id").get<int>()] = {x, y, s.at("width_m").get<double>(), s.at("depth_m").get<double>()};
    }
  }

  draw::RunPicture finish(const std::string& source) {
    if (!have_world) throw std::runtime_error(source + ": no World sample (the map): record from before the server starts, or while it runs");
    for (auto& [id, t] : folder.tracks) p.tracks.push_back(std::move(t));
    p.marks.insert(p.marks.end(), folder.marks.begin(), folder.marks.end());
    for (const auto& [id, b] : movers) p.movers.push_back(b);
    return std::move(p);
  }
};

}  // namespace

draw::RunPicture picture_from_recording(std::istream& recording, const std::string& source) {
  RecordingFolder f;
  std::string line;
  long n = 0;
  while (std::getline(recording, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      if (n == 1 && j.contains("autodrone_recording")) continue;
      if (!j.contains("topic") && j.contains("type") && j.contains("drone"))
        throw std::runtime_error("an event log, not a recording: draw it with --scenario and --events");
      f.sample(j.at("topic").get<std::string>(), j.at("sample"));
    } catch (const nlohmann::json::exception& e) {
      throw bad_line(source, n, std::string("not a recorded sample: ") + e.what());
    } catch (const std::runtime_error& e) {
      throw bad_line(source, n, e.what());
    }
  }
  return f.finish(source);
}

draw::RunPicture picture_from_mcap(const std::string& path) {
  const mcap::Reader bag(path);
  RecordingFolder f;
  for (const mcap::Message& m : bag.messages()) {
    const mcap::Channel& ch = bag.channel(m.channel_id);
    if (ch.message_encoding != "json" || ch.topic.rfind("/autodrone/", 0) != 0) continue;  // the ROS 2 topics repeat what these say
    try {
      f.sample(ch.topic.substr(1), nlohmann::json::parse(m.data));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": channel " + ch.topic + ", message " + std::to_string(m.sequence) + ": " + e.what());
    }
  }
  return f.finish(path);
}

draw::RunPicture picture_from_recording_file(const std::string& path) {
  if (mcap::looks_like_mcap(path)) return picture_from_mcap(path);
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  return picture_from_recording(in, path);
}

}  // namespace autodrone::render
