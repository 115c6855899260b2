# Search for Table 4's fault onset and LOS lookahead (scripts/paper/paper.py search 4), with the circle and
# geometry of Tables 1-2; objective: mean of ln(ftcsim / published)^2 over the 48 cells. 5 x 4 x 6 x 2 = 240 runs.
name: search_table4
base: ../table4_base.yaml
grid:
  controller.lookahead: [0, 0.5, 1, 2, 5]
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [0.0, 20.0]}
