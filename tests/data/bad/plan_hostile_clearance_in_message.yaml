# expect: 3 | mission.goal (1060, 0) lies in the restricted airspace of obstacle 0 | clearance 100.0 m
aircraft: ../../../configs/aircraft/e430.yaml
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [1060, 0], altitude: 300 m, initial_weight: 4600 N, initial_charge: 360000 C}
city: {obstacles: [{x: 1000, y: 0, radius: 40, height: 400}], clearance: 100}
