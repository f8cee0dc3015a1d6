#include "dds_bridge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace autodrone::server {
namespace {

namespace dds = autodrone::dds;
using sim::Vec2;

char* c_str(const std::string& s) { return const_cast<char*>(s.c_str()); }  // DDS only reads while writing

template <class Seq, class E>
void borrow(Seq& seq, std::vector<E>& v) {
  seq._buffer = v.data();
  seq._length = seq._maximum = static_cast<uint32_t>(v.size());
  seq._release = false;
}

builtin_interfaces_msg_dds__Time_ ros_time(double t) {
  const double sec = std::floor(t);
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(std::llround((t - sec) * 1e9) % 1000000000)};
}

const dds::TopicInfo& info(const char* name) { return *dds::find_topic(name); }

template <class T>
dds::Writer<T> writer(const dds::Participant& p, const dds::Topic<T>& t) {
  return dds::Writer<T>(p, t, dds::qos_for(info(t.name().c_str())));
}

}  // namespace

DdsBridge::DdsBridge(dds_domainid_t domain, const sim::World& world, double rate_hz)
    : world_(world),
      period_s_(1.0 / rate_hz),
      participant_(domain, dds::kWriteBatchConfig),
      world_topic_(participant_, autodrone_msg_World_desc, dds::kWorldTopic),
      state_topic_(participant_, autodrone_msg_DroneState_desc, dds::kDroneStateTopic),
      obstacle_topic_(participant_, autodrone_msg_ObstacleState_desc, dds::kObstacleStateTopic),
      plan_topic_(participant_, autodrone_msg_Plan_desc, dds::kPlanTopic),
      event_topic_(participant_, autodrone_msg_Event_desc, dds::kEventTopic),
      status_topic_(participant_, autodrone_msg_Status_desc, dds::kStatusTopic),
      reply_topic_(participant_, autodrone_msg_Reply_desc, dds::kReplyTopic),
      map_topic_(participant_, nav_msgs_msg_dds__OccupancyGrid__desc, dds::kMapTopic),
      poses_topic_(participant_, geometry_msgs_msg_dds__PoseArray__desc, dds::kPosesTopic),
      clock_topic_(participant_, rosgraph_msgs_msg_dds__Clock__desc, dds::kClockTopic),
      order_topic_(participant_, autodrone_msg_OrderRequest_desc, dds::kOrderRequestTopic),
      command_topic_(participant_, autodrone_msg_CommandRequest_desc, dds::kCommandRequestTopic),
      world_writer_(writer(participant_, world_topic_)),
      state_writer_(writer(participant_, state_topic_)),
      obstacle_writer_(writer(participant_, obstacle_topic_)),
      plan_writer_(writer(participant_, plan_topic_)),
      event_writer_(writer(participant_, event_topic_)),
      status_writer_(writer(participant_, status_topic_)),
      reply_writer_(writer(participant_, reply_topic_)),
      map_writer_(writer(participant_, map_topic_)),
      poses_writer_(writer(participant_, poses_topic_)),
      clock_writer_(writer(participant_, clock_topic_)),
      order_reader_(participant_, order_topic_, dds::qos_for(info(dds::kOrderRequestTopic))),
      command_reader_(participant_, command_topic_, dds::qos_for(info(dds::kCommandRequestTopic))),
      requests_(participant_) {
  requests_.add(order_reader_.get());
  requests_.add(command_reader_.get());
  plan_versions_.assign(world.drones().size(), ~0ull);
  plan_leg_empty_.assign(world.drones().size(), 0);
  publisher_ = std::thread([this] { publisher_loop(); });
}

DdsBridge::~DdsBridge() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  if (publisher_.joinable()) publisher_.join();
}

void DdsBridge::publish_world_if_changed() {
  if (world_.map_version() == world_version_) return;
  world_version_ = world_.map_version();
  const planner::Grid& g = world_.map();
  const sim::ScenarioDef& sc = world_.scenario();
  const std::size_t W = static_cast<std::size_t>(g.width()), H = static_cast<std::size_t>(g.height());

  std::vector<autodrone_msg_CellRun> runs;
  std::vector<int8_t> occupancy(W * H, 0);
  for (std::size_t y = 0; y < H; ++y)
    for (std::size_t x = 0; x < W; ++x) {
      if (!g.blocked(static_cast<int>(x), static_cast<int>(y))) continue;
      const std::size_t i = y * W + x;
      occupancy[i] = 100;
      const float h = static_cast<float>(std::min(g.obstacle_height(static_cast<int>(x), static_cast<int>(y)), 3.0e38));
      if (!runs.empty() && runs.back().start + runs.back().length == i && runs.back().height_m == h) ++runs.back().length;
      else runs.push_back({static_cast<uint32_t>(i), 1, h});
    }
  std::vector<autodrone_msg_Base> bases;
  for (const sim::BaseDef& b : sc.bases) bases.push_back({c_str(b.name), {b.position.x(), b.position.y()}, b.drones, b.chargers, b.altitude});
  std::vector<double> layers = sc.layers;
  const auto rects = world_.static_obstacles();
  std::vector<std::vector<autodrone_msg_Point2>> points(rects.size());
  std::vector<autodrone_msg_ObstaclePolygon> polys(rects.size());
  for (std::size_t k = 0; k < rects.size(); ++k) {
    for (const Vec2& v : rects[k].points) points[k].push_back({v.x(), v.y()});
    borrow(polys[k].points, points[k]);
    polys[k].height_m = std::min(rects[k].height_m, 3.0e38);
  }
  autodrone_msg_World w{};
  w.scenario = c_str(sc.name);
  w.version = static_cast<uint32_t>(world_version_);
  w.width_m = g.width_m();
  w.height_m = g.height_m();
  w.cell_size_m = g.cell_size();
  w.width = static_cast<uint32_t>(W);
  w.height = static_cast<uint32_t>(H);
  borrow(w.blocked, runs);
  borrow(w.bases, bases);
  borrow(w.layers_m, layers);
  borrow(w.obstacles, polys);
  world_writer_.write(w);

  // rt/map, as ROS 2's map_server would publish it: row-major from the
  // bottom row, 100 = occupied, 0 = free, origin at the map's lower-left corner.
  static const std::string frame = "map";
  nav_msgs_msg_dds__OccupancyGrid_ m{};
  m.header.stamp = ros_time(world_.time());
  m.header.frame_id = c_str(frame);
  m.info.map_load_time = m.header.stamp;
  m.info.resolution = static_cast<float>(g.cell_size());
  m.info.width = static_cast<uint32_t>(W);
  m.info.height = static_cast<uint32_t>(H);
  m.info.origin.orientation.w = 1;
  borrow(m.data, occupancy);
  map_writer_.write(m);
}

void DdsBridge::publish_plan(int drone, const sim::DronePlan& p) {
  std::vector<autodrone_msg_Point2> leg, stops;
  for (const Vec2& v : p.leg) leg.push_back({v.x(), v.y()});
  for (const Vec2& v : p.stops) stops.push_back({v.x(), v.y()});
  autodrone_msg_Plan s{};
  s.drone = drone;
  s.sim_time = world_.time();
  borrow(s.leg, leg);
  borrow(s.stops, stops);
  std::vector<double> leg_z(p.leg_z);
  borrow(s.leg_z, leg_z);
  s.goal = {p.goal.x(), p.goal.y()};
  s.to_goal = p.to_goal;
  s.planner_us = p.planner_us;
  plan_writer_.write(s);
  plan_versions_[static_cast<std::size_t>(drone)] = p.version;
  plan_leg_empty_[static_cast<std::size_t>(drone)] = p.leg.empty();
}

bool DdsBridge::plan_changed(int drone, const sim::DronePlan& p) const {
  const auto d = static_cast<std::size_t>(drone);
  return p.version != plan_versions_[d] || p.leg.empty() != static_cast<bool>(plan_leg_empty_[d]);
}

void DdsBridge::publish_changed_plans() {
  for (std::size_t d = 0; d < plan_versions_.size(); ++d) {
    const sim::DronePlan p = world_.plan(static_cast<int>(d));
    if (plan_changed(static_cast<int>(d), p)) publish_plan(static_cast<int>(d), p);
  }
}

void DdsBridge::after_step(double wall_s) {
  for (const sim::Event& e : world_.step_events()) {
    event_queue_.push_back(e);
    if (e.drone >= 0 && static_cast<std::size_t>(e.drone) < plan_versions_.size()) {
      const sim::DronePlan p = world_.plan(e.drone);
      if (plan_changed(e.drone, p)) publish_plan(e.drone, p);
    }
    if (e.type == sim::EventType::obstacle_added || e.type == sim::EventType::obstacle_removed) publish_world_if_changed();
  }
  const double sim_now = world_.time();
  // State goes out every 1/rate s of sim time, at most rate times per wall
  // second (fast time), and at least once a wall second (paused).
  // Sim-time ticks on a fixed grid (k / rate), so steps of 1/step_hz do not
  // stretch the period; the wall limit allows some jitter.
  const bool wall_due = wall_s - last_state_wall_ >= 0.8 * period_s_;
  const bool sim_due = sim_now >= next_state_sim_ - 1e-9;
  if (!(wall_due && (sim_due || wall_s - last_state_wall_ >= 1.0))) return;
  last_state_wall_ = wall_s;
  next_state_sim_ = (std::floor(sim_now / period_s_ + 1e-9) + 1) * period_s_;
  auto snap = std::make_unique<Snapshot>();
  snap->sim_time = sim_now;
  snap->drones.assign(world_.drones().begin(), world_.drones().end());
  snap->obstacles = world_.obstacles();
  {
    std::lock_guard lock(mutex_);
    if (pending_) ++snapshots_skipped_;
    pending_ = std::move(snap);  // an unwritten older snapshot is dropped: state is best-effort
  }
  wake_.notify_one();
}

void DdsBridge::publisher_loop() {
  for (;;) {
    std::unique_ptr<Snapshot> snap;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || pending_; });
      if (quit_) return;
      snap = std::move(pending_);
    }
    try {
      write_state_snapshot(snap->drones, snap->obstacles, snap->sim_time);
    } catch (const dds::Error&) {
      // A failed best-effort write loses one snapshot; the next one follows.
    }
  }
}

void DdsBridge::write_state_snapshot(const std::vector<sim::DroneView>& drones, const std::vector<sim::ObstacleView>& obstacles, double sim_time) {
  const double capacity = world_.scenario().drone.battery_wh;
  std::vector<geometry_msgs_msg_dds__Pose_> poses;
  poses.reserve(drones.size());
  for (const sim::DroneView& d : drones) {
    autodrone_msg_DroneState s{};
    s.id = d.id;
    s.sim_time = sim_time;
    s.base = d.base;
    s.phase = static_cast<autodrone_msg_Phase>(d.phase);
    s.x = d.position.x();
    s.y = d.position.y();
    s.z = d.altitude;
    s.vz = d.vertical_speed;
    s.vx = d.velocity.x();
    s.vy = d.velocity.y();
    s.heading_deg = d.heading_deg;
    s.battery_wh = d.battery_wh;
    s.battery_fraction = capacity > 0 ? d.battery_wh / capacity : 0;
    s.payload_kg = d.payload;
    s.order = c_str(d.order);
    s.returning = d.returning;
    s.next_waypoint = {d.next_waypoint.x(), d.next_waypoint.y()};
    state_writer_.write_batched(s);
    ++state_samples_;
    const double half = d.heading_deg * M_PI / 360.0;
    poses.push_back({{d.position.x(), d.position.y(), d.altitude}, {0, 0, std::sin(half), std::cos(half)}});
  }
  for (const sim::ObstacleView& o : obstacles) {
    autodrone_msg_ObstacleState s{};
    s.id = o.id;
    s.name = c_str(o.name);
    s.sim_time = sim_time;
    s.position = {o.position.x(), o.position.y()};
    s.velocity = {o.velocity.x(), o.velocity.y()};
    s.width_m = o.width;
    s.depth_m = o.depth;
    s.height_m = std::min(o.height, 3.0e38);
    obstacle_writer_.write_batched(s);
  }
  state_writer_.flush();
  obstacle_writer_.flush();
  static const std::string frame = "map";
  geometry_msgs_msg_dds__PoseArray_ pa{};
  pa.header.stamp = ros_time(sim_time);
  pa.header.frame_id = c_str(frame);
  borrow(pa.poses, poses);
  poses_writer_.write(pa);
  rosgraph_msgs_msg_dds__Clock_ clock{ros_time(sim_time)};
  clock_writer_.write(clock);
}

void DdsBridge::publish_status(const RunState& run) {
  const sim::Counters m = world_.counters();  // O(1): the status goes out every wall second
  autodrone_msg_Status s{};
  s.sim_time = world_.time();
  s.steps = world_.steps();
  s.step_hz = world_.scenario().step_hz;
  s.real_time_factor = run.real_time_factor;
  s.speed = run.speed;
  s.paused = run.paused;
  s.finished = run.finished;
  s.drones = static_cast<int32_t>(world_.drones().size());
  for (const sim::DroneView& d : world_.drones()) ++s.drones_by_phase[static_cast<int>(d.phase)];
  s.orders = m.orders;
  s.pending = m.pending;
  s.delivered = m.delivered;
  s.rejected = m.rejected;
  s.collisions = m.collisions;
  s.separation_losses = m.separation_losses;
  s.on_time_rate = m.on_time_rate;
  s.deliveries_per_hour = m.deliveries_per_hour;
  s.planner_p99_us = m.planner_us_p99;
  s.state_samples = state_samples_;
  s.state_snapshots_skipped = snapshots_skipped_;
  s.events_queued = event_queue_.size();
  s.resumed = run.resumed;
  s.resumed_at = run.resumed_at;
  status_writer_.write(s);
}

std::size_t DdsBridge::flush_events() {
  while (!event_queue_.empty()) {
    const sim::Event& e = event_queue_.front();
    autodrone_msg_Event s{};
    s.seq = event_seq_;
    s.time = e.time;
    const std::string type = sim::to_string(e.type);
    s.type = c_str(type);
    s.drone = e.drone;
    s.order = c_str(e.order);
    s.detail = c_str(e.detail);
    s.where = {e.where.x(), e.where.y()};
    s.z = e.altitude;
    if (!event_writer_.write(s)) break;  // a reader's history is full: retry after the next step
    ++event_seq_;
    event_queue_.pop_front();
  }
  return event_queue_.size();
}

std::vector<Request> DdsBridge::take_requests() {
  std::vector<Request> out;
  order_reader_.take([&](const autodrone_msg_OrderRequest& s, const dds_sample_info_t&) { out.push_back(decode_order(s)); });
  command_reader_.take([&](const autodrone_msg_CommandRequest& s, const dds_sample_info_t&) { out.push_back(decode_command(s)); });
  return out;
}

void DdsBridge::reply(const Request& r, bool accepted, const std::string& reason, const std::string& subject) {
  autodrone_msg_Reply s{};
  s.client_id = c_str(r.client_id);
  s.request_id = r.request_id;
  s.accepted = accepted;
  s.reason = c_str(reason);
  s.subject = c_str(subject);
  s.sim_time = world_.time();
  // Replies are keep-all; if a dead client's history is full, the reply is
  // dropped rather than stalling the server (that client cannot read it).
  (void)reply_writer_.write(s);
}

void DdsBridge::wait_for_requests(std::chrono::nanoseconds timeout) { requests_.wait(timeout); }

bool DdsBridge::replies_reach_every_client() const {
  return reply_writer_.matched() >= order_reader_.matched() + command_reader_.matched();
}

void DdsBridge::shutdown(const RunState& run) {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
    pending_.reset();
  }
  wake_.notify_all();
  if (publisher_.joinable()) publisher_.join();
  flush_events();
  publish_status(run);
  for (const sim::DroneView& d : world_.drones()) {
    autodrone_msg_DroneState s{};
    s.id = d.id;
    s.order = c_str(d.order);
    state_writer_.dispose(s);
    autodrone_msg_Plan p{};
    p.drone = d.id;
    plan_writer_.dispose(p);
  }
  for (const sim::ObstacleView& o : world_.obstacles()) {
    autodrone_msg_ObstacleState s{};
    s.id = o.id;
    s.name = c_str(o.name);
    obstacle_writer_.dispose(s);
  }
  // The reply to a stop (and the last events) must reach their readers
  // before the participant goes: unacknowledged reliable samples die with
  // it, and on a loaded machine the client then waits for a reply that never
  // comes. Bounded, as a reader that went away never acknowledges.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  auto left = [&] { return std::max(std::chrono::milliseconds(1), std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now())); };
  (void)reply_writer_.wait_for_acks(left());
  (void)event_writer_.wait_for_acks(left());
  (void)status_writer_.wait_for_acks(left());
}

}  // namespace autodrone::server
