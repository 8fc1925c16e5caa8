# expect: 2 | city.no_fly_zones: z1: floor 200 m is above the ceiling 100 m
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: {lon: 24.9360, lat: 60.1655}, goal: {lon: 24.9525, lat: 60.1775}, altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}
city: {no_fly_zones: plan_geo_zone_floor_above_ceiling.geojson}
