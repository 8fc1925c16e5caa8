# The international scenario with the air density that reproduces the paper's printed results
# (docs/paper-notes.md): 0.3653 kg/m^3, ISA near 11 km, instead of the printed 0.4135 kg/m^3.
aircraft: aircraft/efanx.yaml
costs:
  time: 1800 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0.115 USD/kWh
mission:
  distance: 450 km
  altitude: 10 km
  air_density: 0.3653 kg/m^3
  initial_weight: 430000 N
  initial_charge: 1516000 C
  gravity: 9.8
