# A small city: 400 m x 300 m at 2 m precision, buildings of two heights, two
# bases, two cruise altitudes and a crane that swings across a street.
name: small-city
seed: 7
end_time: 3600
world: {width: 400, height: 300, cell: 2}
map:
  polygons:
    - {box: [60, 40, 120, 100], height: 45}
    - {box: [150, 30, 190, 140], height: 25}
    - {box: [220, 60, 300, 90], height: 70}
    - {box: [230, 150, 260, 260], height: 40}
    - {points: [[80, 160], [140, 150], [150, 210], [90, 230]], height: 55}
    - {box: [300, 180, 360, 240], height: 20}
    - {box: [320, 20, 380, 50], height: 90}
bases:
  - {name: west, position: [20, 20], drones: 3}
  - {name: east, position: [390, 290], drones: 2}
drone: {cruise_speed: 12, acceleration: 3, radius: 0.5, battery_wh: 250}
perception: {radius: 60, time: 2}
layers: [30, 60]
clearance: 1.5
moving_obstacles:
  - {name: crane, size: [4, 20], height: 80, route: [[200, 150], [210, 230]], speed: 1.5}
orders:
  - {id: o1, to: [340, 120], payload: 0.8, release: 0, deadline: 600}
  - {id: o2, to: [110, 130], payload: 0.5, release: 10}
  - {id: o3, to: [280, 270], payload: 1.2, release: 20, deadline: 900}
  - {id: o4, to: [30, 280], payload: 0.3, release: 60}
  - {id: o5, to: [200, 20], payload: 1.0, release: 90}
  - {id: o6, to: [360, 150], payload: 0.4, release: 120}
order_stream: {count: 12, rate_per_hour: 60, start: 150, payload: [0.2, 1.5], deadline_after: 1200}
events:
  - {time: 300, add_obstacle: {box: [100, 260, 160, 290], height: 100}}
expect: {all_delivered: true, max_collisions: 0, max_separation_losses: 0, max_failures: 0, min_on_time_rate: 0.9, max_greedy_ratio: 1.6}
