# Table 3's assumption search, widened to durations of 1-60 s, for the line-of-sight axis comparison of
# docs/two-fault-control.md (scripts/two_fault/report.py los-axis runs it once per los_axis).
# 36 targets x 13 durations x 4 configurations x 6 pairs = 11232 runs.
name: los_axis_search_table3
base: ../table3_base.yaml
grid:
  trajectory.target: [[1, 1, 0], [1, 2, 0], [1, 3, 0], [1, 4, 0], [1, 6, 0], [1, 8, 0], [2, 1, 0], [2, 2, 0], [2, 3, 0], [2, 4, 0], [2, 6, 0], [2, 8, 0], [3, 1, 0], [3, 2, 0], [3, 3, 0], [3, 4, 0], [3, 6, 0], [3, 8, 0], [4, 1, 0], [4, 2, 0], [4, 3, 0], [4, 4, 0], [4, 6, 0], [4, 8, 0], [6, 1, 0], [6, 2, 0], [6, 3, 0], [6, 4, 0], [6, 6, 0], [6, 8, 0], [8, 1, 0], [8, 2, 0], [8, 3, 0], [8, 4, 0], [8, 6, 0], [8, 8, 0]]
  simulation.duration: [1, 1.5, 2, 2.5, 3, 4, 5, 7.5, 10, 15, 20, 30, 60]
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [0.0]}
