# configs/efanx-whole.yaml's E-Fan X flown from take-off to landing from London Heathrow to
# Paris Charles de Gaulle through the real ECMWF forecast of configs/efanx-weather.yaml (the
# 5 deg sample of tests/data/weather: u on 1000-400 hPa, v on 1000, 700 and 500 hPa, no
# temperature, so the air is ISA's), leaving at 18:00 UTC. The climb, each candidate cruise
# altitude and the descent meet the forecast's wind at their own altitude, where and when the
# aircraft is there (the times iterated until they settle). The candidates stop at 5,500 m:
# v is given up to 500 hPa (about 5,570 m). The airports' elevations (Heathrow 25 m, Charles
# de Gaulle 119 m, from their AIPs) lie below the lowest level, 1000 hPa (about 110 m in ISA):
# hold_edges holds the wind there at its 1000 hPa value (without it: exit 2, naming the level).
aircraft:
  name: Airbus E-Fan X (whole flight, ECMWF weather)
  wing_area: 77.3 m^2
  cd0: 0.028
  cd2: 0.026
  tsfc: 2.55e-5 kg/N/s
  battery_voltage: 3000 V
  battery_capacity: 1560 kWh
  electrical_efficiency: 0.9
  hybridization: 0.25
  fuel_heating_value: 11.94 kWh/kg
  empty_mass: 25645 kg
  max_takeoff_mass: 44225 kg
  max_mach: 0.73
  cl_max: 1.5
  stall_margin: 1.2
  max_power: 9 MW
  max_climb_rate: 3000 ft/min
  max_descent_rate: 3000 ft/min
  ceiling: FL310
costs:
  time: 1800 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0.115 USD/kWh
mission:
  profile: whole
  departure_elevation: 25 m
  destination_elevation: 119 m
  route: {from: {lon: -0.45, lat: 51.47}, to: {lon: 2.55, lat: 49.01}}
  altitude: {choose: [1500 m, 5500 m], step: 500 m}
  initial_weight: 430000 N
  initial_charge: 1516000 C
  gravity: 9.8
  reserve: {rule: faa-ifr, alternate: 200 km, contingency: 5 %, hybridization: 0}
weather:
  file: ../tests/data/weather/uv_on_different_levels.grib
  departure: 2017-10-18T18:00Z
  member: 0
  hold_edges: true
