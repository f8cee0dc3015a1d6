# A delivery world on the MovingAI benchmark map dao/den520d.map (copied into scenarios/maps,
# source in scenarios/maps/SOURCE.md), 2 m per cell (tools/make_scenarios.cpp).
# Orders go to random free points: those no drone can reach (a pocket closed
# off, a passage too narrow for the drone and its clearance, beyond the battery)
# are rejected with their reason; every other one is delivered.
name: map-den520d
seed: 3
end_time: 10800
world: {cell: 2}
map:
  movingai: ../maps/dao/den520d.map
bases:
  - {name: base, position: [17, 89], drones: 4}
drone: {cruise_speed: 10, acceleration: 3, battery_wh: 600, radius: 0.5}
clearance: 0.8
perception: {radius: 60, time: 2}
layers: [30]
memory: drone
order_stream: {count: 20, rate_per_hour: 120, start: 0, payload: [0.2, 1.0]}
expect: {all_settled: true, min_delivered: 20, max_greedy_ratio: 1.3, max_collisions: 0, max_separation_losses: 0, max_failures: 0}
