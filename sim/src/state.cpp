// Building the state of a scenario: the world as it is at time 0.
#include "state.hpp"

#include "airspace.hpp"
#include "fleet.hpp"
#include "physics.hpp"

#include <algorithm>
#include <cmath>

namespace autodrone::sim {
namespace {

// Conservative inflation blocks whole cells, so a clearance needs cells
// finer than the corridors it must fit through.
int refinement(const ScenarioDef& sc) {
  if (sc.perception_cell > 0) return static_cast<int>(std::lround(sc.map.cell_size() / sc.perception_cell));
  return std::clamp(static_cast<int>(std::ceil(sc.map.cell_size() / (sc.drone.radius + sc.clearance) - 1e-9)), 1, 4);
}

}  // namespace

State::State(const ScenarioDef& sc)
    : truth(sc.map),
      dt(1.0 / sc.step_hz),
      rng(sc.seed),
      refine(refinement(sc)),
      // A drone moves at most cruise / step_hz per step (0.24 m at 12 m/s and
      // 50 Hz), less than its radius, against obstacles at least a cell wide:
      // it cannot tunnel, so continuous collision would only cost time.
      physics(sc.drone.cruise_speed / sc.step_hz >= sc.drone.radius),
      index(sc.map.width_m(), sc.map.height_m()),
      pad_owner(sc.bases.size(), -1),
      base_open(sc.bases.size(), 1),
      layer_choices(sc.layers.size(), 0) {
  build_statics(sc, *this);
  for (const MovingObstacleDef& m : sc.moving) {
    Moving mv(m);
    mv.pos = m.route[0];
    physics.add_mover(mv.pos, m.width, m.depth, layer_bits(sc.layers, m.height));
    moving.push_back(mv);
  }
  for (std::size_t b = 0; b < sc.bases.size(); ++b)
    for (int k = 0; k < sc.bases[b].drones; ++k) {
      Drone d;
      d.view.id = physics.add_drone(sc.bases[b].position, sc.drone.radius, sc.drone.empty_mass);
      d.view.base = static_cast<int>(b);
      d.view.position = sc.bases[b].position;
      d.view.altitude = sc.bases[b].altitude;
      d.view.battery_wh = sc.drone.battery_wh;
      drones.push_back(std::move(d));
    }
  for (const OrderDef& o : sc.orders) orders.emplace_back(o);
  generate_orders(sc, *this);
  std::stable_sort(orders.begin(), orders.end(), [](const Order& a, const Order& b) { return a.def.release < b.def.release; });
  for (std::size_t i = 0; i < orders.size(); ++i) queue_order(*this, i);
  for (std::size_t i = 0; i < sc.events.size(); ++i) timed_order.push_back(i);
  std::stable_sort(timed_order.begin(), timed_order.end(), [&](std::size_t a, std::size_t b) { return sc.events[a].time < sc.events[b].time; });
  views.reserve(drones.size());
  for (const Drone& d : drones) views.push_back(d.view);
}

}  // namespace autodrone::sim
