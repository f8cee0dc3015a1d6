#pragma once
// Room: physics. Owns the Box2D world: the static obstacles as boxes, the
// moving obstacles as kinematic bodies, the drones as dynamic discs, and the
// contacts a step begins. The only room that includes Box2D; this header names
// no Box2D type. Drones and movers are addressed by their index (a drone's id).
//
// Collision filtering: an obstacle carries one category bit per cruise layer it
// reaches above (bit k: taller than layer k); a drone on layer k carries bit
// 8 + k and collides with obstacles on bit k and with drones on its layer.

#include "autodrone/planner/grid.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace autodrone::sim {

using planner::Vec2;

/// A float pair, as Box2D stores positions and velocities: kept in floats so
/// that what callers compute from them (speeds, headings) is what they always were.
struct Vec2f {
  float x = 0, y = 0;
};

/// A static obstacle box: cells x0..x1, y0..y1 (inclusive) of `cell` m, with
/// the layers it blocks (category bits).
struct StaticBox {
  int x0, y0, x1, y1;
  double cell;
  std::uint16_t layer_bits;
};

/// A contact that began in the last step: a drone with another drone, or with an obstacle (-1).
struct Contact {
  int drone = 0;
  int other_drone = -1;
};

/// Collision category of obstacles taller than `height` m on the given layers (bit k: layer k).
std::uint16_t layer_bits(std::span<const double> layers, double height);

class Physics {
 public:
  /// An empty world. `continuous`: continuous collision (tunnelling checks) on.
  explicit Physics(bool continuous);
  ~Physics();
  Physics(Physics&&) noexcept;
  Physics& operator=(Physics&&) noexcept;

  /// Replaces every static body by the given boxes (layer_bits 0: not created, nothing can hit it).
  void set_statics(std::span<const StaticBox> boxes);
  /// Adds a moving obstacle (next index) as a width x depth m box centred at `at`.
  int add_mover(const Vec2& at, double width, double depth, std::uint16_t bits);
  /// Teleports mover `id` to `at` and stops it (a turn at a waypoint).
  void place_mover(int id, const Vec2& at);
  /// Sets mover `id`'s velocity, m/s.
  void set_mover_velocity(int id, const Vec2& v);

  /// Adds a parked (disabled) drone disc of `radius` m and `mass` kg at `at`; its index is its id.
  int add_drone(const Vec2& at, double radius, double mass);
  /// Enables (airborne in the plane) or disables (parked, or flying vertically) drone `id`.
  void set_drone_enabled(int id, bool enabled);
  /// Whether drone `id` is in the physics world (not parked, not flying vertically).
  bool drone_enabled(int id) const { return enabled_[static_cast<std::size_t>(id)] != 0; }
  Vec2f drone_position(int id) const;
  Vec2f drone_velocity(int id) const;
  /// Sets drone `id`'s velocity, m/s (doubles rounded to floats, as Box2D keeps them).
  void set_drone_velocity(int id, const Vec2& v);
  /// Stops drone `id` dead: its velocity becomes 0.
  void stop_drone(int id);
  /// Teleports drone `id` to `at` (snapping onto a waypoint).
  void place_drone(int id, const Vec2& at);
  /// Sets the drone's mass (kg), scaling its rotational inertia alike.
  void set_drone_mass(int id, double mass);
  /// Puts the drone on cruise layer `layer` (0-based) for collision filtering;
  /// -1: it collides with nothing in Box2D (flight off the layers, where the
  /// 3D accounting alone counts its contacts).
  void set_drone_layer(int id, int layer);

  /// Advances the world by dt seconds (velocity-controlled flight: few solver iterations).
  void step(double dt);
  /// Contacts begun since the last call, in the order Box2D reported them.
  std::vector<Contact> take_contacts();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<char> enabled_;  // per drone, mirrors the body's enabled flag
};

}  // namespace autodrone::sim
