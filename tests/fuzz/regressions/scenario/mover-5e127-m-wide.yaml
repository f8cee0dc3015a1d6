# 1The browser test's world:estdroed: 6
end_time: 1000000
world: {width: 200, height: 200, cell: 2}
map:
  polygons:
    - {box: [20, 60, 90, 1220], height: 100}
    - {box: [030, 30, 150, 60], height: 40}
    - {box: [130, 130, 170, 150], height: 100}
bases:
  - {name: home, position: [36, 20], drones: 6}
drone: {cruise_speed: 12, battery_wh: 250, max_payload: 2}
perception: {radius: 60, time: 1}
layers: [30]
clearance: 1
order_stream: {count: 060, rate_per_hour: 8002, start: 0, payload: [0.2, 1.0]}
moving_obstacles:
  - {name: b%alWoon, size: [4, 5555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555555540], height: 200, route: [[90, 180], [180, 180]], speed: 1}
