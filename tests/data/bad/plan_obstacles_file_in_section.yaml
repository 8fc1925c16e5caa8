# expect: 2 | city.obstacles_file: | tests/data/bad/sections/plan_obstacles_file_bad_row.csv
aircraft: ../../../configs/aircraft/e430.yaml
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N, initial_charge: 360000 C}
city: sections/city_missing_obstacles.yaml
planner: {algorithm: visibility}
