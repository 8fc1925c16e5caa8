# expect: 2 | city.random.radius
aircraft: ../../../configs/aircraft/e430.yaml
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N, initial_charge: 360000 C}
city: {random: {buildings: 10, extent: [1000, 1000], radius: [10, .inf], height: [300, 400]}}
