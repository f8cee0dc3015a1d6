# The browser test's world: 200 m x 200 m at 2 m, a few buildings, a balloon,
# one base with six drones and a stream of orders, so that drones fly while
# the page is looked at. It runs until the test stops it.
name: view-test
seed: 7
end_time: 1000000
world: {width: 200, height: 200, cell: 2}
map:
  polygons:
    - {box: [60, 60, 90, 120], height: 100}
    - {box: [120, 30, 150, 60], height: 40}
    - {box: [130, 130, 170, 150], height: 100}
bases:
  - {name: home, position: [20, 20], drones: 6}
drone: {cruise_speed: 12, battery_wh: 250, max_payload: 2}
perception: {radius: 60, time: 1}
layers: [30]
clearance: 1
order_stream: {count: 400, rate_per_hour: 400, start: 0, payload: [0.2, 1.0]}
moving_obstacles:
  - {name: balloon, size: [4, 4], height: 200, route: [[20, 180], [180, 180]], speed: 1}
