# expect: 2 | mission.altitude: 'nan' is not a finite number
aircraft:
  name: test
  wing_area: 77.3 m^2
  cd0: 0.028
  cd2: 0.026
  tsfc: 2.55e-5 kg/N/s
  battery_voltage: 3000 V
  battery_capacity: 1560 kWh
  electrical_efficiency: 0.9
  hybridization: 0.25
costs:
  time: 1800 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0.115 USD/kWh
mission:
  distance: 450 km
  altitude: nan
  initial_weight: 430000 N
  initial_charge: 1516000 C
