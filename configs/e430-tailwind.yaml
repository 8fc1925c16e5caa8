# The paper's urban leg (configs/e430.yaml: the E430 at 300 m over 10.73 km) with a 10 kn
# tailwind and a 4 kn crosswind from the right (headwind -10 kn, crosswind -4 kn).
# Illustrative winds.
aircraft: aircraft/e430.yaml
costs:
  time: 1.8 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0 USD/kWh
mission:
  distance: 10.73 km
  altitude: 300 m
  air_density: 1.2 kg/m^3
  initial_weight: 4600 N
  initial_charge: 360000 C
  gravity: 9.8
  wind: {headwind: -10 kn, crosswind: -4 kn}
