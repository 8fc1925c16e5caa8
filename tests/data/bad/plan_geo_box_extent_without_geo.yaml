# expect: 2 | city.extent: [[xmin, ymin], [xmax, ymax]] needs geographic input
aircraft: ../../../configs/aircraft/drone.yaml
costs: {time: 5 USD/h, electricity: 0.2 USD/kWh, fuel: 0}
mission: {start: [0, 0], goal: [100, 100], altitude: 25 m, initial_mass: 25 kg, initial_soc: 1}
city: {obstacles: [{x: 50, y: 0, radius: 5, height: 100}], extent: [[-10, -10], [200, 200]]}
