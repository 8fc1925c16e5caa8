# The paper's urban scenario (configs/e430.yaml) with a truthful battery: a 36-cell lithium
# pack whose open-circuit voltage sags from 4.1 to 3.3 V a cell over the discharge (a test
# curve of the usual shape, not Yuneec's data sheet), an internal resistance of 0.08 ohm, a 3C
# current limit, a cut-off of 3.0 V a cell, and the pack's wear priced by a Woehler curve (a
# 20,000 USD pack rated 2,000 cycles at 80 % depth). The 13.32 kWh are the energy from empty
# to full, so the charge capacity follows from the curve.
aircraft:
  name: Yuneec E430 (battery model)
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
  distance: 10.73 km
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_soc: 0.95
  gravity: 9.8
