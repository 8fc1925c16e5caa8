# The paper's urban scenario (Section V-B, Tables III-IV) as a straight leg: the E430 at 300 m
# over 10.73 km, the flown length that the paper's 297 s, 10.7 Ah and 0.23 USD imply
# (docs/paper-notes.md; the printed 10.294 km is shorter than the straight line start-goal).
aircraft: aircraft/e430.yaml
costs:
  time: 1.8 USD/h             # 0.0005 USD/s
  electricity: 0.06 USD/kWh
  fuel: 0 USD/kWh
mission:
  distance: 10.73 km
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_charge: 360000 C    # 100 Ah
  gravity: 9.8
