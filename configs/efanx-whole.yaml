# The E-Fan X (configs/efanx.yaml's airframe) flown from take-off to landing: from sea level to
# sea level over the paper's 450 km, at the cheapest cruise altitude from 3,000 m to 12,000 m,
# keeping the FAA IFR reserve (14 CFR 91.167: to an alternate 200 km away, then 45 minutes at
# normal cruising speed) with a 5 % contingency, flown on the engines alone (hybridization 0:
# at the aircraft's 25 % electric share the reserve would need more charge than the pack holds).
# Limits for the climb and descent, which the paper's level cruise never needed: the BAe 146's
# maximum operating Mach number 0.73 (EASA type-certificate data sheet EASA.A.182), a clean
# maximum lift coefficient of 1.5 with the usual 1.2 margin over the stall (an estimate), and
# a propulsive power of at most 9 MW: four 31 kN engines (Lycoming ALF 502R, the BAe 146-100's)
# at a climb speed of about 75 m/s give 9.3 MW. Climb and descent at most 3,000 ft/min.
# The model's max_power does not lapse with altitude, so without a ceiling the cheapest
# candidate would be the top of the range: the ceiling is the BAe 146's published service
# ceiling, 31,000 ft (FL310, 9,449 m); the candidates above it are listed, not flown, and the
# cheapest is the highest under it (solve says so).
aircraft:
  name: Airbus E-Fan X (whole flight)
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
  distance: 450 km
  altitude: {choose: [3000 m, 12000 m], step: 500 m}
  initial_weight: 430000 N
  initial_charge: 1516000 C
  gravity: 9.8
  reserve: {rule: faa-ifr, alternate: 200 km, contingency: 5 %, hybridization: 0}
