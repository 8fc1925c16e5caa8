# An all-electric air taxi with tilting rotors, from vertiport to vertiport 40 km apart: hover
# at take-off (30 s, rising to 15 m) and at landing (45 s), climb, cruise at the cheapest
# altitude from 300 m to 1,500 m, descent; EASA Part-NCO's helicopter final reserve (NCO.OP.126,
# VFR: 20 minutes at holding speed 1,500 ft above the destination).
# A generic air taxi of about the size of the Joby S4: 2,177 kg (4,800 lb, the maximum take-off
# weight in the FAA's proposed airworthiness criteria for the Joby JAS4-1, 2022) and six 2.9 m
# rotors (39.6 m^2 of disk). The wing (12 m^2, aspect ratio about 9.5, span efficiency 0.75 ->
# cd2 0.045), cd0, the 150 kWh pack, the figure of merit 0.7 (typical of good rotors) and the
# 300 kW cruise power are round-number estimates, not manufacturer data.
aircraft:
  name: Air taxi (tilt-rotor, estimates)
  wing_area: 12 m^2
  cd0: 0.035
  cd2: 0.045
  battery_voltage: 800 V
  battery_capacity: 150 kWh
  electrical_efficiency: 0.85
  hybridization: 1
  empty_mass: 1700 kg
  max_takeoff_mass: 2177 kg
  cl_max: 1.4
  max_power: 300 kW
  max_airspeed: 89 m/s          # 200 mph
  max_climb_rate: 1000 ft/min
  max_descent_rate: 800 ft/min
  vtol: {disk_area: 39.6 m^2, figure_of_merit: 0.7}
costs:
  time: 720 USD/h              # pilot, aircraft and operations by the hour
  electricity: 0.15 USD/kWh
  fuel: 0 USD/kWh
mission:
  profile: whole
  distance: 40 km
  altitude: {choose: [300 m, 1500 m], step: 150 m}
  hover: {takeoff: 30 s, landing: 45 s, height: 15 m}
  initial_mass: 2177 kg
  initial_soc: 1
  reserve_soc: 0.1
  reserve: {rule: easa-nco-helicopter}
