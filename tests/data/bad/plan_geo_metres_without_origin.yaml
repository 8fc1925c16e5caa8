# expect: 2 | city.origin: required when mission.start is given in metres
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [100, 100], altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}
city: {buildings: {file: plan_geo_no_height.geojson, default_height: 10 m}}
