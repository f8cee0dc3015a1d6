# A rubble field after an earthquake, from a bird's-eye image (disaster.png, dark =
# obstacle, 1 m per pixel; tools/make_scenarios.cpp). Perception reaches only 50 m, so
# each journey takes many stops; new collapses appear while the drones fly.
name: disaster
seed: 5
end_time: 7200
world: {cell: 1}
map:
  png: disaster.png
  threshold: 0.5
  height: 40
bases:
  - {name: camp, position: [30, 30], drones: 4}
drone: {cruise_speed: 10, acceleration: 3, battery_wh: 300, radius: 0.4}
clearance: 0.8
perception: {radius: 50, time: 2}
layers: [20, 50]
orders:
  - {id: survivor-1, to: [560, 560], payload: 1.0, release: 0}
  - {id: survivor-2, to: [540, 120], payload: 1.0, release: 60}
  - {id: survivor-3, to: [120, 560], payload: 1.0, release: 120}
  - {id: survivor-4, to: [330, 420], payload: 1.0, release: 180}
  - {id: survivor-5, to: [450, 300], payload: 1.0, release: 240}
  - {id: survivor-6, to: [250, 200], payload: 1.0, release: 300}
  - {id: survivor-7, to: [580, 380], payload: 1.0, release: 360}
  - {id: survivor-8, to: [380, 580], payload: 1.0, release: 420}
events:
  - {time: 120, add_obstacle: {box: [300, 330, 330, 345], height: 60}}
  - {time: 400, add_obstacle: {points: [[470, 430], [500, 440], [485, 470]], height: 60}}
  - {time: 700, add_obstacle: {box: [200, 480, 215, 520], height: 60}}
expect: {all_delivered: true, max_collisions: 0, max_separation_losses: 0, max_failures: 0, max_greedy_ratio: 3.0}
