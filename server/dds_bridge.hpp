#pragma once
// The one place where the simulation meets DDS: publishes the world, the
// drones, the obstacles, plans, events and status, and reads the clients'
// requests. Backpressure (docs/dds.md): state is best-effort and published
// from a second thread from the latest snapshot, so a slow subscriber only
// makes it skip snapshots; events are reliable and never dropped: when a
// reader's history is full the server queues them and retries after each step.

#include "requests.hpp"
#include "autodrone/dds/topics.hpp"
#include "autodrone/sim/world.hpp"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace autodrone::server {

/// The run's state as the Status topic reports it.
struct RunState {
  double real_time_factor = 0;
  double speed = 1;  ///< 0 = as fast as possible
  bool paused = false;
  bool finished = false;
  bool resumed = false;    ///< resumed from a journal
  double resumed_at = 0;   ///< sim time of the resume, s
};

class DdsBridge {
 public:
  /// Creates every reader and writer on `domain`. rate_hz: DroneState rate (> 0).
  DdsBridge(dds_domainid_t domain, const sim::World& world, double rate_hz);
  ~DdsBridge();

  /// Publishes World and rt/map if the static map changed since the last call.
  void publish_world_if_changed();
  /// After a step: queues its events and republishes the plans of drones that
  /// have events; hands a state snapshot to the publisher thread when due.
  void after_step(double wall_s);
  /// Publishes every plan whose leg changed (a periodic sweep).
  void publish_changed_plans();
  /// Publishes Status (and rt/clock).
  void publish_status(const RunState& run);
  /// Writes queued events until the writer's history is full. Returns the number still queued.
  std::size_t flush_events();
  /// Takes every pending request.
  std::vector<Request> take_requests();
  /// Answers a request on the Reply topic.
  void reply(const Request& r, bool accepted, const std::string& reason, const std::string& subject);
  /// Whether a reply written now reaches every client that can send requests:
  /// the Reply writer matches at least as many readers as the request readers
  /// match writers. (Discovery is not symmetric: a client may see the server
  /// before the server sees the client's reply reader.)
  bool replies_reach_every_client() const;
  /// Waits up to `timeout` for a request to arrive.
  void wait_for_requests(std::chrono::nanoseconds timeout);
  /// Final Status, then disposes the drone, obstacle and plan instances.
  void shutdown(const RunState& run);

 private:
  void publisher_loop();
  void publish_plan(int drone, const sim::DronePlan& p);
  bool plan_changed(int drone, const sim::DronePlan& p) const;
  void write_state_snapshot(const std::vector<sim::DroneView>& drones, const std::vector<sim::ObstacleView>& obstacles, double sim_time);

  const sim::World& world_;
  double period_s_;
  dds::Participant participant_;
  dds::Topic<autodrone_msg_World> world_topic_;
  dds::Topic<autodrone_msg_DroneState> state_topic_;
  dds::Topic<autodrone_msg_ObstacleState> obstacle_topic_;
  dds::Topic<autodrone_msg_Plan> plan_topic_;
  dds::Topic<autodrone_msg_Event> event_topic_;
  dds::Topic<autodrone_msg_Status> status_topic_;
  dds::Topic<autodrone_msg_Reply> reply_topic_;
  dds::Topic<nav_msgs_msg_dds__OccupancyGrid_> map_topic_;
  dds::Topic<geometry_msgs_msg_dds__PoseArray_> poses_topic_;
  dds::Topic<rosgraph_msgs_msg_dds__Clock_> clock_topic_;
  dds::Topic<autodrone_msg_OrderRequest> order_topic_;
  dds::Topic<autodrone_msg_CommandRequest> command_topic_;
  dds::Writer<autodrone_msg_World> world_writer_;
  dds::Writer<autodrone_msg_DroneState> state_writer_;
  dds::Writer<autodrone_msg_ObstacleState> obstacle_writer_;
  dds::Writer<autodrone_msg_Plan> plan_writer_;
  dds::Writer<autodrone_msg_Event> event_writer_;
  dds::Writer<autodrone_msg_Status> status_writer_;
  dds::Writer<autodrone_msg_Reply> reply_writer_;
  dds::Writer<nav_msgs_msg_dds__OccupancyGrid_> map_writer_;
  dds::Writer<geometry_msgs_msg_dds__PoseArray_> poses_writer_;
  dds::Writer<rosgraph_msgs_msg_dds__Clock_> clock_writer_;
  dds::Reader<autodrone_msg_OrderRequest> order_reader_;
  dds::Reader<autodrone_msg_CommandRequest> command_reader_;
  dds::WaitSet requests_;

  std::uint64_t world_version_ = ~0ull;
  std::uint64_t event_seq_ = 0;
  std::deque<sim::Event> event_queue_;
  std::vector<std::uint64_t> plan_versions_;  // last published, per drone
  std::vector<std::uint8_t> plan_leg_empty_;
  double next_state_sim_ = 0, last_state_wall_ = -1e300;

  // The publisher thread: the latest snapshot, replaced if not yet written.
  struct Snapshot {
    double sim_time = 0;
    std::vector<sim::DroneView> drones;
    std::vector<sim::ObstacleView> obstacles;
  };
  std::mutex mutex_;
  std::condition_variable wake_;
  std::unique_ptr<Snapshot> pending_;
  bool quit_ = false;
  std::atomic<std::uint64_t> state_samples_{0}, snapshots_skipped_{0};
  std::thread publisher_;
};

}  // namespace autodrone::server
