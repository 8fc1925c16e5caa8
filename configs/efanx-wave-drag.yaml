# The paper's international scenario at the density that reproduces its printed results
# (configs/efanx-paper-results.yaml, 0.3653 kg/m^3: the paper's optimum flies Mach 0.92), with
# compressibility: the Korn equation (Mcrit = k_A/cos L - (t/c)/cos^2 L - C_L/(10 cos^3 L)
# - 0.108) and Lock's rise 20 (M - Mcrit)^4, the wave-drag model OpenAP uses. The BAe 146 wing:
# 15 deg quarter-chord sweep and a conventional section about 13 % thick (k_A 0.87), which
# puts Mcrit near 0.70 at cruise lift. README "A truthful aircraft" compares the optimum with
# and without wave drag, and with max_mach: 0.73 as well.
aircraft:
  name: Airbus E-Fan X (wave drag)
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
  wave_drag:
    sweep: 15 deg
    thickness_ratio: 0.13
    airfoil_factor: 0.87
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
