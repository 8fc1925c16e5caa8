# The E-Fan X from London Heathrow to Paris Charles de Gaulle at 5,000 m through the ten
# members of an ERA5 ensemble (the 3 deg sample of tests/data/weather, 2017-01-01 00:00 to
# 2017-01-02 12:00 UTC every 12 h), leaving at 06:00 UTC: one solve per member. The sample
# holds temperature and geopotential but no wind, so this is still air: what changes from
# member to member is the air, the pressure at 5,000 m from each member's geopotential and the
# density (p / R T) and speed of sound from its temperature (the route's mean, one density
# for the level cruise). summary.json's "ensemble" gives each member's DOC and flight time
# and their spread (mean, std, min, max, 10th and 90th percentiles).
aircraft: aircraft/efanx.yaml
costs:
  time: 1800 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0.115 USD/kWh
mission:
  route: {from: {lon: -0.45, lat: 51.47}, to: {lon: 2.55, lat: 49.01}}
  altitude: 5000 m
  initial_weight: 430000 N
  initial_charge: 1516000 C
  gravity: 9.8
weather:
  file: ../tests/data/weather/era5-levels-members.grib
  departure: 2017-01-01T06:00Z
  members: all
