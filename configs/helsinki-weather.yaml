# The drone of configs/helsinki.yaml across central Helsinki at 150 m, in the wind of a real
# ECMWF forecast (the 5 deg sample of tests/data/weather, valid 2017-10-18 18:00 UTC): the
# wind field over the city at the cruise altitude (about 995 hPa in ISA, between the file's
# 1000 and 850 hPa levels) and the departure time, through the same field machinery as a
# wind_field file (a 17 x 17 grid over the planning area). The file has no temperature: the
# air is ISA's. At 5 deg the forecast is nearly uniform over a city; it shows the plumbing.
aircraft: aircraft/drone.yaml
costs:
  time: 5 USD/h
  electricity: 0.20 USD/kWh
  fuel: 0 USD/kWh
mission:
  start: {lon: 24.9360, lat: 60.1655}
  goal: {lon: 24.9525, lat: 60.1775}
  altitude: 150 m
  initial_mass: 25 kg
  initial_soc: 1.0
  reserve_soc: 0.2
city:
  buildings: {file: helsinki-buildings.geojson, default_height: 18 m, level_height: 3 m}
  no_fly_zones: helsinki-zones.geojson
  clearance: 5 m
planner:
  algorithm: informed_rrt_star
  samples: 1000
  seed: 1
weather:
  file: ../tests/data/weather/uv_on_different_levels.grib
  departure: 2017-10-18T18:00Z
