# A sheltered corridor: the Yuneec E430 crosses a 20 km x 8 km random city (the paper's density
# and building sizes) from west to east at 300 m, where a stream of easterly wind (air moving
# west at up to 12 m/s, a headwind on the straight line) blows along the middle of the city and
# dies away to calm 3 km north and south of it (configs/wind-field-stream.csv: a 41 x 33 grid of
# x, y, u, v, made by the formula u = -12 exp(-((y - 4000 m) / 1200 m)^2) m/s, v = 0;
# illustrative, not measured). The exact planner does not take a wind field: informed RRT*
# starts from the exact still-air route and bends it out of the stream. summary.json compares
# with that still-air route flown in the same wind (still_air_route_doc_usd).
aircraft: aircraft/e430.yaml
costs:
  time: 1.8 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0 USD/kWh
mission:
  start: [500, 4000]
  goal: [19500, 4000]
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_charge: 360000 C
  gravity: 9.8
  wind_field: wind-field-stream.csv
city:
  random: {buildings: 1600, extent: [20000, 8000], radius: [20, 80], height: [200, 400], seed: 3}
planner:
  algorithm: informed_rrt_star
  samples: 3000
  sampling: gaussian
  sigma: 2500 m
  seed: 1
  shortcut: true
