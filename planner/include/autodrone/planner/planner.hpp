#pragma once
// Shortest obstacle-free path for a point drone on an occupancy grid
// (Jana & Jana, "AutoDrone", section "Destination to Base-Station Shortest Path").
//
// Build once per map (slow, reusable), then query many times (fast). A query
// never throws: its result carries a status and a reason (out_of_memory
// included).
//
// Semantics (all methods): the drone is a point that may fly anywhere in the
// closed free cells. It may run along an edge of a blocked cell whose other side
// is free and may pass through a vertex where blocked cells touch only
// diagonally (the "squeeze"; PlannerDef::allow_squeeze = false forbids it). It
// never enters a blocked cell, never runs along an edge shared by two blocked
// cells, never leaves the map (outside the map counts as blocked).

#include "autodrone/planner/grid.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace autodrone::planner {

enum class Method {
  paper,  ///< the paper's obstacle graph, four visibility cases, rotating sweep, Dijkstra
  fast,   ///< any-angle A* over cones of visibility rooted at convex corners (Anya / Polyanya family)
};

enum class Status {
  found,             ///< a shortest path was found
  unreachable,       ///< both endpoints valid, no obstacle-free path joins them
  invalid_endpoint,  ///< an endpoint lies inside an obstacle or outside the map (see reason)
  out_of_memory,     ///< the query could not get the memory it needed; no answer (Planner::plan says what the planner keeps)
};

/// Which endpoint a query refused (Status::invalid_endpoint), so that callers
/// branch on it rather than on the reason's words.
enum class Endpoint { none, start, destination };

/// Name of a status as used in JSON ("found", "unreachable", "invalid_endpoint", "out_of_memory").
const char* to_string(Status s);
/// Name of a method ("paper", "fast").
const char* to_string(Method m);

/// How a planner is built. Defaults give the paper's semantics with the fast method.
struct PlannerDef {
  Method method = Method::fast;
  bool allow_squeeze = true;  ///< may pass where blocked cells touch only at a corner
  double clearance_m = 0.0;   ///< keep at least this far (metres, >= 0) from every obstacle
  /// Fast method, after warm_up(): landmarks (0 to kMaxLandmarks) whose
  /// distances tighten the search's bound on long queries. Built only where
  /// ways between nearby corners run 7 % or more past the straight line
  /// (rooms, mazes, caves, random maps cut into pockets), not on open random
  /// ground. Each costs a Dijkstra over the edges at warm-up and 8 bytes a
  /// corner. Lengths are the same with any number; 0 turns them off.
  int landmarks = 8;
  static constexpr int kMaxLandmarks = 16;
};

/// Result of one query. Lengths in metres, headings in degrees counter-clockwise
/// from +x in [0, 360), times in microseconds.
struct PlanResult {
  Status status = Status::unreachable;
  std::string reason;             ///< why, for anything but found
  Endpoint bad_endpoint = Endpoint::none;  ///< the refused endpoint, for invalid_endpoint
  double length = 0.0;            ///< path length, metres (0 unless found)
  std::vector<Vec2> waypoints;    ///< S, the deflection points, D (metres)
  std::vector<double> headings_deg;  ///< heading of each leg (waypoints.size() - 1 of them)
  std::size_t vertices = 0;       ///< vertices of the graph searched (incl. S and D)
  std::size_t edges = 0;          ///< visibility edges: paper, in the graph; fast, examined by this query
  std::size_t expanded = 0;       ///< nodes expanded by the search
  double build_us = 0.0;          ///< time spent building map data, incl. this query's share
  double query_us = 0.0;          ///< time of this query
  bool found() const { return status == Status::found; }
};

/// A cell whose occupancy changed (a slowly moving obstacle moved).
struct CellChange {
  Cell cell;
  bool blocked = false;
  double height_m = 1e9;
};

/// What a planner's engine holds at a moment: the map data its queries and
/// warm_up() have built so far (fast method; the paper method builds its
/// whole graph at construction and reports only `nodes`).
struct PlannerStats {
  std::size_t nodes = 0;    ///< search nodes of the map (convex corners, and diagonal touches with the squeeze)
  std::size_t lists = 0;    ///< nodes whose tangent edges are cached
  std::size_t edges = 0;    ///< cached directed edges, over all lists
  bool reach = false;       ///< reach boxes bound the edges that end in dead ends (docs/planner.md, "Reach")
  int landmarks = 0;        ///< landmarks in use (0 until warm_up(), and after any change)
  bool caching = true;      ///< false once a cold planner found open ground: corners without a list stay without
};

/// A planner for one map. Not thread-safe: use one per thread (they are cheap to
/// construct from the same Grid).
class Planner {
 public:
  /// Builds the planner's map data for `grid` (copied; inflated by the clearance).
  /// Throws MapError if def.clearance_m is negative or not finite, if
  /// def.landmarks is not 0 to 16, or if the fast method is asked for a map
  /// of 2^31 cell corners or more.
  Planner(const Grid& grid, PlannerDef def = {});
  /// The same, taking the grid over instead of copying it (a 1024 x 1024 map
  /// is 4 MB: its copy, and the first touch of the copy's pages, were part of
  /// every build).
  Planner(Grid&& grid, PlannerDef def = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// Shortest obstacle-free path from `from` to `to` (metres, world frame).
  /// Never throws. A query that runs out of memory (std::bad_alloc anywhere
  /// in it) answers Status::out_of_memory; the planner then drops its map
  /// data, which a failed search may have left half made (a corner's list of
  /// edges cut short would hide edges from every later search), and builds
  /// it again from the map as it is now, updates included: what warm_up()
  /// built is gone until it is called again. If even that build fails, the
  /// next call builds it (a query until then answers out_of_memory too).
  PlanResult plan(const Vec2& from, const Vec2& to);

  /// Applies changed cells (given on the original, un-inflated map) and updates
  /// the map data incrementally; returns the time taken in microseconds.
  double update(std::span<const CellChange> changes);

  /// Builds now what queries would otherwise build as they go (fast method:
  /// every corner's tangent edges, so that no search sends cones from a corner);
  /// returns the time taken in microseconds (wall clock). Worth it for many
  /// queries on one map; memory grows with the edges (see the README's
  /// figures). The corners' scans are shared among `threads` threads (at
  /// least 1; the calling thread is one of them; a thread that cannot be
  /// started leaves its share to the others); the result is the same for
  /// any number. Throws std::bad_alloc if memory runs out; the planner's
  /// answers are still a fresh one's (it keeps the edge lists only if every
  /// one was made).
  double warm_up(unsigned threads = 1);

  /// What the planner holds now: nodes, cached lists and edges, and which of
  /// the fast method's aids are on. Cheap (a few counters). All zero while
  /// the map data is dropped (after a query that ran out of memory, until a
  /// build succeeds: see plan).
  PlannerStats stats() const;

  /// The grid as given (before clearance inflation).
  const Grid& grid() const;
  /// The grid the search runs on (after clearance inflation).
  const Grid& search_grid() const;
  const PlannerDef& def() const { return def_; }
  /// Time spent building map data at construction, microseconds.
  double build_us() const { return build_us_; }

 private:
  struct State;  // the grids and the method's engine
  void build(Grid&& grid);
  PlanResult plan_or_throw(const Vec2& from, const Vec2& to);  // plan, std::bad_alloc let through
  PlannerDef def_;
  double build_us_ = 0.0;
  std::unique_ptr<State> state_;
};

/// Checks that the polyline `path` (metres) stays in the closed free cells of
/// `grid` under the given squeeze rule; on failure `why` (if given) says where.
bool path_is_free(const Grid& grid, std::span<const Vec2> path, bool allow_squeeze, std::string* why = nullptr);

/// The centre of a free cell of pl's search grid next to q (metres; within
/// two cells), reached from q without entering an obstacle, nearest first;
/// none if there is none. The planner inflates whole cells, conservatively: a
/// point a clearance away from every obstacle can still lie in an inflated
/// cell (a stop on the edge of the inflated region, the same point rounded in
/// another grid's frame), where a plan would refuse to start although the
/// drone is clear. Callers move such an endpoint there.
std::optional<Vec2> free_centre_near(const Planner& pl, const Vec2& q);

/// Heading of the leg a -> b, degrees counter-clockwise from +x in [0, 360).
double heading_deg(const Vec2& a, const Vec2& b);

}  // namespace autodrone::planner
