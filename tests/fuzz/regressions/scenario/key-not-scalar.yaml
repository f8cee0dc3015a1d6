# A small city: 400 m x 300 m at 2 m precision, buildings of two heights, two
# bases, two cruise alti0tudes and a crane that swings across a street.
name: small-city
seed: 8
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
  - {name: east, !osition: [390, 290], drones:dy_ratio: 1.6}
