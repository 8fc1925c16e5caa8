# expect: 3 | mission.goal | lies in the restricted airspace of no-fly zone 'illustrative zone (not real)' (0 m to 120 m)
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: {lon: 24.9360, lat: 60.1655}, goal: {lon: 24.9447, lat: 60.1712}, altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}
city: {no_fly_zones: ../../../configs/helsinki-zones.geojson}
