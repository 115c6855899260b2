# Table 4: the 6 active pairs x configurations 1-4 on the circle: 24 runs.
name: paper_table4
base: table4_base.yaml
grid:
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [20.0]}
