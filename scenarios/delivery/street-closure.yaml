# A walled district reachable by one street, closed from 1200 s to 3000 s (a closure with a
# published end): orders into the district meanwhile are held, drones that find the street
# closed give their order back to the book, and once it reopens the memory of the closure
# (older than forget_after) is tried again. Every order is delivered.
name: street-closure
seed: 5
end_time: 14400
world: {width: 1000, height: 1000, cell: 2}
map:
  polygons:
    - {box: [500, 500, 504, 900], height: 200}
    - {box: [500, 896, 900, 900], height: 200}
    - {box: [896, 500, 900, 900], height: 200}
    - {box: [500, 500, 900, 504], height: 200}
    - {box: [200, 200, 260, 300], height: 50}
    - {box: [650, 200, 700, 300], height: 80}
bases:
  - {name: a, position: [100, 100], drones: 8}
  - {name: b, position: [300, 800], drones: 8}
drone: {cruise_speed: 12, acceleration: 3, battery_wh: 400}
perception: {radius: 80, time: 2}
layers: [30, 60, 90]
clearance: 1.5
memory: fleet
order_stream: {count: 400, rate_per_hour: 400, start: 0, payload: [0.2, 1.0]}
events:
  - {time: 0, remove_obstacle: {box: [500, 680, 504, 720]}}
  - {time: 1200, add_obstacle: {box: [500, 680, 504, 720], height: 200}}
  - {time: 3000, remove_obstacle: {box: [500, 680, 504, 720]}}
expect: {all_delivered: true, max_collisions: 0, max_separation_losses: 0, max_failures: 0}
