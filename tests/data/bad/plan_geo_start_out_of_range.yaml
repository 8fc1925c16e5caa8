# expect: 2 | mission.start.lat: Input should be less than or equal to 90
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: {lon: 24.9360, lat: 160.1655}, goal: {lon: 24.9525, lat: 60.1775}, altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}
city: {buildings: {file: plan_geo_no_height.geojson, default_height: 10 m}}
