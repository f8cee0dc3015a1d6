# The DDS tests' world: 100 m x 100 m at 2 m, one tower, a walled pocket in
# the north-east corner (unreachable), a 20 m building, one base with three drones. No orders:
# the tests submit them. It runs until a client stops it.
name: dds-tiny
seed: 3
end_time: 1000000
world: {width: 100, height: 100, cell: 2}
map:
  polygons:
    - {box: [40, 40, 60, 60], height: 100}
    - {box: [76, 76, 100, 80], height: 100}
    - {box: [76, 76, 80, 100], height: 100}
    - {box: [16, 40, 26, 50], height: 20}   # a low building with a pad on its roof
bases:
  - {name: home, position: [10, 10], drones: 3}
drone: {cruise_speed: 12, battery_wh: 250, max_payload: 2}
perception: {radius: 40, time: 1}
layers: [30]
clearance: 1
moving_obstacles:
  - {name: balloon, size: [4, 4], height: 200, route: [[20, 80], [60, 80]], speed: 1}
