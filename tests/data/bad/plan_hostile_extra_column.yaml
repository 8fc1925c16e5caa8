# expect: 2 | has column(s) doc-aero does not use: name
aircraft: ../../../configs/aircraft/e430.yaml
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N, initial_charge: 360000 C}
city: {obstacles_file: plan_hostile_extra_column.csv}
