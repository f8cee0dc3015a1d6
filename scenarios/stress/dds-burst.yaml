# Stress over DDS (run by tests/dds/stress_test.sh with real client processes):
# the small city with twelve drones while clients burst 100 orders at it over
# DDS, thirty subscribers join and leave (killed with -9), and one subscriber
# stalls. What must hold: every request answered (accepted, or rejected with a
# reason), every order delivered or rejected with its reason, nobody hit, the
# real-time factor at the requested speed, memory flat.
name: stress-dds-burst
seed: 21
end_time: 14400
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
  - {name: west, position: [20, 20], drones: 6}
  - {name: east, position: [390, 290], drones: 6}
drone: {cruise_speed: 12, acceleration: 3, radius: 0.5, battery_wh: 250}
perception: {radius: 60, time: 2}
layers: [30, 60]
clearance: 1.5
order_stream: {count: 20, rate_per_hour: 60, start: 0, payload: [0.2, 1.5]}
expect: {all_settled: true, max_collisions: 0, max_separation_losses: 0, max_failures: 0}
