# expect: 2 | city: give exactly one of obstacles, obstacles_file and random, or none of them with buildings, osm or no_fly_zones
aircraft: ../../../configs/aircraft/e430.yaml
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N, initial_charge: 360000 C}
city: {obstacles: [], obstacles_file: x.csv}
