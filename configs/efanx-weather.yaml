# The E-Fan X from London Heathrow to Paris Charles de Gaulle through a real ECMWF forecast (the 5 deg sample
# of tests/data/weather: u and v on pressure levels, run 2017-10-18 12:00 UTC, valid 18:00
# and 00:00), leaving at 18:00 UTC at 5,000 m (about 540 hPa in ISA: the file has no
# geopotential, so pressure is the ISA pressure altitude, and no temperature, so the air is
# ISA's). The route crosses the grid's seam at 0 deg longitude. The wind at each point is
# taken at the time the aircraft is there (the times are iterated until they settle).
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
  file: ../tests/data/weather/uv_on_different_levels.grib
  departure: 2017-10-18T18:00Z
  member: 0
