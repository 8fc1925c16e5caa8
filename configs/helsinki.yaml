# A small electric drone across central Helsinki at 25 m above ground, where only the tallest
# buildings (Hotelli Torni, 70 m, and a dozen of 27-39 m) block, around an illustrative no-fly
# zone (configs/helsinki-zones.geojson: made up for the example, not a real restriction).
# Building footprints: configs/helsinki-buildings.geojson, converted from an OpenStreetMap
# extract (© OpenStreetMap contributors, ODbL 1.0) by bench/make_helsinki_geojson.py; heights
# from the height tag, else building:levels x 3 m, else 18 m (the median of the tagged ones).
aircraft: aircraft/drone.yaml
costs:
  time: 5 USD/h
  electricity: 0.20 USD/kWh
  fuel: 0 USD/kWh
mission:
  start: {lon: 24.9360, lat: 60.1655}
  goal: {lon: 24.9525, lat: 60.1775}
  altitude: 25 m
  initial_mass: 25 kg
  initial_soc: 1.0
  reserve_soc: 0.2
city:
  buildings: {file: helsinki-buildings.geojson, default_height: 18 m, level_height: 3 m}
  no_fly_zones: helsinki-zones.geojson
  clearance: 5 m
planner:
  algorithm: visibility
