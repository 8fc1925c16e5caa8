# A small all-electric fixed-wing delivery drone (illustrative figures, not a type certificate):
# 25 kg take-off mass, 1.2 m^2 wing of aspect ratio 10 (C_D2 = 1 / (pi e AR) with e = 0.8),
# a 12S lithium-ion pack of 1.5 kWh at 44.4 V.
name: electric delivery drone (illustrative)
wing_area: 1.2 m^2
cd0: 0.03
cd2: 0.04
battery_voltage: 44.4 V
battery_capacity: 1.5 kWh
electrical_efficiency: 0.75
hybridization: 1
empty_mass: 20 kg
max_takeoff_mass: 25 kg
cl_max: 1.3
max_airspeed: 35 m/s
