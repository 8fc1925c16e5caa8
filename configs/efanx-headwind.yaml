# The paper's international scenario (configs/efanx.yaml: Montreal to New York, 450 km at
# 10 km, the printed density) in a westerly jet-stream wind of 60 kn from 250 degrees, on the
# route's true course of about 225 degrees (Montreal -> New York is south-south-west): a
# headwind of about 54 kn and a crosswind of about 25 kn. Illustrative winds, not a forecast.
aircraft: aircraft/efanx.yaml
costs:
  time: 1800 USD/h
  electricity: 0.06 USD/kWh
  fuel: 0.115 USD/kWh
mission:
  distance: 450 km
  altitude: 10 km
  air_density: 0.4135 kg/m^3
  initial_weight: 430000 N
  initial_charge: 1516000 C
  gravity: 9.8
  course: 225 deg
  wind: {speed: 60 kn, direction: 250 deg}
