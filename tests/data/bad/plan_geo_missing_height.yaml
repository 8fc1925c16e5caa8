# expect: 2 | city.buildings: 1 of 2 footprints have neither 'height' nor 'building:levels' (e.g. way/2): set default_height
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: {lon: 24.9360, lat: 60.1655}, goal: {lon: 24.9525, lat: 60.1775}, altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}
city: {buildings: plan_geo_no_height.geojson}
