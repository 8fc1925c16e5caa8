# Trade study on the paper's international scenario (configs/efanx.yaml, Airbus E-Fan X): the
# direct operating cost against range and hybridization, the paper's discussion of fuel
# against electric made into a table. 17 ranges x 6 hybridizations = 102 cases.
#   doc-aero sweep configs/sweep-hybridization.yaml --plot
# With more electric thrust the battery (421 Ah) binds sooner: on long routes the optimum flies
# slower to keep charge (a shadow price of battery energy), then the mission is infeasible.
base: efanx.yaml
vary:
  mission.distance: {start: "100 km", stop: "900 km", num: 17}
  aircraft.hybridization: [0, 0.1, 0.2, 0.25, 0.3, 0.4]
