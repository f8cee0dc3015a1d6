# den520d with two bases (from issue 13): drones were lost here on accepted orders, their stops
# on the edge of the inflated region where the next plan could not start. Every order is reachable.
name: den520d-two-bases
seed: 17
end_time: 43200
world: {cell: 2}
map:
  movingai: ../maps/dao/den520d.map
bases:
  - {name: b0, position: [63.0, 135.0], drones: 4}
  - {name: b1, position: [409.0, 385.0], drones: 4}
drone: {cruise_speed: 10, acceleration: 3, battery_wh: 3000, radius: 0.4}
clearance: 0.5
perception: {radius: 60, time: 2}
layers: [30]
memory: drone
order_stream: {count: 30, rate_per_hour: 240, start: 0, payload: [0.2, 1.0]}
expect: {all_settled: true, min_delivered: 30, max_greedy_ratio: 2.8, max_collisions: 0, max_separation_losses: 0, max_failures: 0}
