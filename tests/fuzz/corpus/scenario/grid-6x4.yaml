# 6 x 4 cells of 3 units, 5 obstacles (the paper's Fig. 3a size): a layout of our own (tools/paper_layouts.cpp, seed 2).
# One drone flies from S (bottom-left cell) to D (top-right cell) and back. The
# drone is nearly a point, as in the paper. The planner's shortest S-D path is
# pinned in grid-6x4.expected.json and checked by tests/scenarios.
name: paper-grid-6x4
seed: 1
end_time: 3600
world: {cell: 3}
map:
  rows: |
    ......
    ...#..
    .#...#
    .#..#.
bases:
  - {name: S, position: [1.5, 1.5], drones: 1}
drone: {radius: 0.1, cruise_speed: 5, acceleration: 2}
clearance: 0.05
perception: {radius: 20, time: 1}
layers: [30]
orders:
  - {id: S-to-D, to: [16.5, 10.5], payload: 0.2}
expect: {all_delivered: true, max_collisions: 0, max_separation_losses: 0, max_failures: 0}
