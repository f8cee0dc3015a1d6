// Room: movers (see movers.hpp).
#include "movers.hpp"

namespace autodrone::sim {

void next_route_waypoint(const MovingObstacleDef& def, std::size_t& next, int& direction) {
  const std::size_t n = def.route.size();
  if (def.loop) {
    next = (next + 1) % n;
    return;
  }
  if ((direction > 0 && next + 1 == n) || (direction < 0 && next == 0)) direction = -direction;
  next = static_cast<std::size_t>(static_cast<int>(next) + direction);
}

void advance_on_route(const MovingObstacleDef& def, double distance, Vec2& pos, std::size_t& next, int& direction) {
  double left = distance;
  for (int guard = 0; left > 0 && guard < 10000; ++guard) {
    const Vec2 target = def.route[next];
    const double dist = (target - pos).norm();
    if (dist > left) { pos += (target - pos) * (left / dist); return; }
    left -= dist;
    pos = target;
    next_route_waypoint(def, next, direction);
  }
}

Vec2 route_position_after(const Moving& m, double t) {
  Vec2 pos = m.pos;
  std::size_t next = m.next;
  int direction = m.direction;
  if (m.def.speed > 0) advance_on_route(m.def, m.def.speed * t, pos, next, direction);
  return pos;
}

void move_obstacles(State& st) {
  for (std::size_t i = 0; i < st.moving.size(); ++i) {
    Moving& m = st.moving[i];
    if (m.def.speed <= 0) continue;
    const Vec2 target = m.def.route[m.next];
    Vec2 to = target - m.pos;
    double dist = to.norm();
    if (dist <= m.def.speed * st.dt) {
      m.pos = target;
      next_route_waypoint(m.def, m.next, m.direction);
      st.physics.place_mover(static_cast<int>(i), m.pos);
      m.vel = {0, 0};
      continue;
    }
    const Vec2 v = to / dist * m.def.speed;
    m.vel = v;
    m.pos += v * st.dt;
    st.physics.set_mover_velocity(static_cast<int>(i), v);
  }
}

}  // namespace autodrone::sim
