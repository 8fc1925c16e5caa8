# expect: 3 | mission.start (lon 24.940250, lat 60.170250) lies in the restricted airspace of building way/1 (20.0 m)
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: {lon: 24.94025, lat: 60.17025}, goal: {lon: 24.9525, lat: 60.1775}, altitude: 15 m, initial_mass: 25 kg, initial_soc: 1}
city: {buildings: {file: plan_geo_no_height.geojson, default_height: 10 m}}
