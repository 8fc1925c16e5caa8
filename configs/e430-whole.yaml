# The E430 with its truthful battery (configs/e430-battery.yaml: a sagging open-circuit voltage,
# 0.08 ohm, 3C, a 3.0 V/cell cut-off, Woehler wear) flown from take-off to landing: 60 km from
# an airfield at 120 m to one at 40 m, at the cheapest cruise altitude from 300 m to 3,000 m,
# with EASA Part-NCO's day VFR final reserve (NCO.OP.125: 30 minutes, here at the best-endurance
# airspeed 1,500 ft above the destination). Climb limits: the E430's 40 kW motor (Yuneec's
# published rating) as the largest propulsive power, 800 ft/min up and 1,000 ft/min down.
aircraft:
  name: Yuneec E430 (battery model, whole flight)
  wing_area: 11.37 m^2
  cd0: 0.035
  cd2: 0.009
  battery_voltage:
    state_of_charge: [0.0, 0.1, 0.5, 0.9, 1.0]
    volts: [118.8, 126.0, 133.2, 144.0, 147.6]
  battery_capacity: 13.32 kWh
  battery_resistance: 0.08 ohm
  max_c_rate: 3 /h
  min_battery_voltage: 108 V
  electrical_efficiency: 0.7
  hybridization: 1
  empty_mass: 302 kg
  max_takeoff_mass: 472 kg
  cl_max: 1.5
  max_power: 40 kW
  max_climb_rate: 800 ft/min
  max_descent_rate: 1000 ft/min
costs:
  time: 1.8 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0 USD/kWh
  battery_wear:
    pack_price: 20000 USD
    cycle_life: 2000
    at_depth: 0.8
    exponent: 1.5
mission:
  profile: whole
  distance: 60 km
  departure_elevation: 120 m
  destination_elevation: 40 m
  altitude: {choose: [300 m, 3000 m], step: 300 m}
  initial_weight: 4600 N
  initial_soc: 0.95
  reserve_soc: 0.05
  gravity: 9.8
  reserve: {rule: easa-nco-aeroplane-day}
