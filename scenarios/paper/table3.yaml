# Table 3: the 6 active pairs x configurations 1-4: 24 runs.
name: paper_table3
base: table3_base.yaml
grid:
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [0.0]}
