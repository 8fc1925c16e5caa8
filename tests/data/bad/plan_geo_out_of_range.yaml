# expect: 2 | city.buildings: | b1: coordinates out of range: (lon, lat) = (385000, 6.672e+06)
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: {lon: 24.9360, lat: 60.1655}, goal: {lon: 24.9525, lat: 60.1775}, altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}
city: {buildings: plan_geo_out_of_range.geojson}
