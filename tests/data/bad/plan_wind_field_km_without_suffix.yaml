# expect: 2 | mission.wind_field: | has x values only 0.5 m apart | at least 1 m apart | x_km
aircraft: ../../../configs/aircraft/e430.yaml
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, initial_weight: 4600 N, initial_charge: 360000 C, wind_field: plan_wind_field_km_without_suffix.csv}
city: {obstacles: [{x: 500, y: 0, radius: 100, height: 400}]}
planner: {algorithm: informed_rrt_star, samples: 20}
