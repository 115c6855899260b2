# Search for Table 1's open geometry and heading (scripts/paper/paper.py search 1): pinv runs only; the
# objective is the mean of ln(ftcsim / published)^2 over Table 1's 8 pinv cells. 2 x 8 x 8 x 4 = 512 runs.
name: search_table1
base: ../table12_base.yaml
grid:
  trajectory.heading: [fixed, tangent]
  robot.half_length: [0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5]
  robot.half_width: [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45]
  controller.allocation: [pinv]
  faults: {wheels: [single], health: [0.0], onset: [20.0]}
