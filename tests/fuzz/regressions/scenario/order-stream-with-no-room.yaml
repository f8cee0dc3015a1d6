# The browser tesime: 1000000
world: {width: 200, height: 200, cell: 3}
map:
  polygons:
    - {box: [30, 60, 90, 120], height: 100}
    - {box: [060, 30, 360, 60], height: 40}
    - {box: [130, 13
, 170, 150], height: 200}
bases:
  - {name: home, position: [51, 31], drones: 2}
drone: {cruise_speed: 12, battery_wh: 250, max_payload: 2}
perception: {radius: 60, time: 1}
layers: [30]
clearance: 46
order_stream: {count: 0606025, start: 0, payload: [0.2, 1.0]}
moving_obstacles:
  - {name: b%alWoon, size: [4, 40], height: 200, route: [[90, 180], [180, 180]], speed: 1}
