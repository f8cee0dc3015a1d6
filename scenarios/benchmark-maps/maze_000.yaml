# A delivery world on the MovingAI benchmark map mazes/maze_000.map (copied into scenarios/maps,
# source in scenarios/maps/SOURCE.md), 4 m per cell (tools/make_scenarios.cpp).
# Orders go to random free points: those no drone can reach (a pocket closed
# off, a passage too narrow for the drone and its clearance, beyond the battery)
# are rejected with their reason; every other one is delivered.
name: map-maze_000
seed: 3
end_time: 43200
world: {cell: 4}
map:
  movingai: ../maps/mazes/maze_000.map
bases:
  - {name: base, position: [2, 6], drones: 2}
drone: {cruise_speed: 10, acceleration: 3, battery_wh: 3000, radius: 0.4}
clearance: 0.5
perception: {radius: 100, time: 2}
layers: [30]
memory: fleet
order_stream: {count: 4, rate_per_hour: 120, start: 0, payload: [0.2, 1.0]}
expect: {all_settled: true, min_delivered: 4, max_greedy_ratio: 2.8, max_collisions: 0, max_separation_losses: 0, max_failures: 0}
