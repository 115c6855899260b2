# Search for Table 3's lost set-point and run length (scripts/paper/paper.py search 3), with the geometry
# of Tables 1-2; objective: mean of ln(ftcsim / published)^2 over the 48 cells. 36 x 7 x 4 x 6 = 6048 runs.
name: search_table3
base: ../table3_base.yaml
grid:
  trajectory.target: [[1, 1, 0], [1, 2, 0], [1, 3, 0], [1, 4, 0], [1, 6, 0], [1, 8, 0], [2, 1, 0], [2, 2, 0], [2, 3, 0], [2, 4, 0], [2, 6, 0], [2, 8, 0], [3, 1, 0], [3, 2, 0], [3, 3, 0], [3, 4, 0], [3, 6, 0], [3, 8, 0], [4, 1, 0], [4, 2, 0], [4, 3, 0], [4, 4, 0], [4, 6, 0], [4, 8, 0], [6, 1, 0], [6, 2, 0], [6, 3, 0], [6, 4, 0], [6, 6, 0], [6, 8, 0], [8, 1, 0], [8, 2, 0], [8, 3, 0], [8, 4, 0], [8, 6, 0], [8, 8, 0]]
  simulation.duration: [5, 7.5, 10, 15, 20, 30, 60]
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [0.0]}
