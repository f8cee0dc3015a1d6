# A study on the README's city: the south-west base's fleet, one cruise layer
# or three, and both layer rules, ten seeds less seven (three), so that it runs
# in minutes on two cores. autodrone-sweep run scenarios/sweeps/city-fleet.yaml --out build/sweep/city-fleet
base: ../delivery/city.yaml
vary:
  bases[0].drones: [5, 17, 30]
  layers: [[30], [30, 60, 90]]
  layer_choice: [fewest_cells, shortest]
seeds: [1, 2, 3]
metrics: [delivered, on_time_rate, energy_wh, energy_wh_per_delivery, real_time_factor]
