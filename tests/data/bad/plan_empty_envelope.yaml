# expect: 3 | infeasible mission: no airspeed satisfies the aircraft's limits
aircraft:
  name: E430 with an empty envelope (stall 58 m/s x 1.2 above the 20 m/s maximum)
  wing_area: 11.37 m^2
  cd0: 0.035
  cd2: 0.009
  battery_voltage: 133.2 V
  battery_capacity: 13.32 kWh
  electrical_efficiency: 0.7
  hybridization: 1
  cl_max: 0.2
  max_airspeed: 20
costs: {time: 1.8 USD/h, electricity: 0.06 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [1000, 0], altitude: 300 m, air_density: 1.2, initial_weight: 4600 N, initial_charge: 360000 C}
city: {obstacles: [{x: 500, y: 0, radius: 100, height: 400}]}
planner: {algorithm: visibility}
