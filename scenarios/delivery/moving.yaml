# Slowly moving obstacles crossing the corridors that the optimal paths use
# (tools/make_scenarios.cpp): two walls with three gaps each, a vehicle or a
# crane sweeping across every gap. Nobody may be hit.
name: moving
seed: 9
end_time: 7200
world: {width: 600, height: 300, cell: 2}
map:
  polygons:
    - {box: [200, 0, 210, 42], height: 100}
    - {box: [200, 58, 210, 142], height: 100}
    - {box: [200, 158, 210, 242], height: 100}
    - {box: [200, 258, 210, 300], height: 100}
    - {box: [400, 0, 410, 42], height: 100}
    - {box: [400, 58, 410, 142], height: 100}
    - {box: [400, 158, 410, 242], height: 100}
    - {box: [400, 258, 410, 300], height: 100}
bases:
  - {name: west, position: [30, 150], drones: 4}
  - {name: east, position: [570, 150], drones: 2}
drone: {cruise_speed: 12, acceleration: 3, battery_wh: 250}
perception: {radius: 60, time: 2}
layers: [30]
clearance: 1.5
moving_obstacles:
  - {name: sweeper-1, size: [4, 4], height: 100, route: [[220, 25], [220, 75]], speed: 1.2}
  - {name: sweeper-2, size: [4, 4], height: 100, route: [[220, 125], [220, 175]], speed: 1.4}
  - {name: sweeper-3, size: [4, 4], height: 100, route: [[220, 225], [220, 275]], speed: 1.6}
  - {name: sweeper-4, size: [4, 4], height: 100, route: [[420, 25], [420, 75]], speed: 1.8}
  - {name: sweeper-5, size: [4, 4], height: 100, route: [[420, 125], [420, 175]], speed: 2}
  - {name: sweeper-6, size: [4, 4], height: 100, route: [[420, 225], [420, 275]], speed: 1.2}
  - {name: truck, size: [6, 3], height: 100, route: [[300, 20], [300, 280]], speed: 2.0}
order_stream: {count: 40, rate_per_hour: 60, start: 0, payload: [0.2, 1.5]}
expect: {all_settled: true, min_delivered: 38, max_collisions: 0, max_separation_losses: 0, max_failures: 0}
