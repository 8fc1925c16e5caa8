# The paper's international scenario (Section V-A, Tables I-II), Montreal to New York, as
# printed: 450 km at 10 km altitude with the printed density 0.4135 kg/m^3 (ISA at 10 km).
# docs/paper-notes.md: the paper's printed results (1,638 s, 1,072 kg, 396 Ah, 2,362.16 USD) are
# reproduced only with about 0.3653 kg/m^3; see configs/efanx-paper-results.yaml.
aircraft: aircraft/efanx.yaml
costs:
  time: 1800 USD/h            # block-hour cost, 0.5 USD/s
  electricity: 0.06 USD/kWh
  fuel: 0.115 USD/kWh         # kerosene at 1.12 USD/L
mission:
  distance: 450 km
  altitude: 10 km
  air_density: 0.4135 kg/m^3
  initial_weight: 430000 N
  initial_charge: 1516000 C
  gravity: 9.8                # the paper's value
