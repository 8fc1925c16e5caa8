# Urban air mobility: the DOC matrix between six vertiports in the paper's city
# (configs/city.yaml: the Yuneec E430 at 300 m among 500 random buildings), every ordered pair
# flown on the exact shortest path (tangent visibility graph), 30 cases.
#   doc-aero sweep configs/sweep-vertiports.yaml --plot
# North-West and South-East are the paper's start and goal.
base: city.yaml
routes:
  points: sweep-vertiports.csv
  pairs: all
vary:
  planner.algorithm: [visibility]
  planner.reference: [false]
