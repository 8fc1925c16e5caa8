# expect: 2 | mission.goal.0
aircraft: ../../../configs/aircraft/e430.yaml
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [.inf, 0], altitude: 300 m, initial_weight: 4600 N, initial_charge: 360000 C}
city: {obstacles: [{x: 500, y: 0, radius: -5, height: 400}]}
