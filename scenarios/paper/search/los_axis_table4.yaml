# Table 4's assumption search, widened to look-aheads of 0-40 s, for the line-of-sight axis comparison of
# docs/two-fault-control.md (scripts/two_fault/report.py los-axis runs it once per los_axis).
# 8 look-aheads x 4 configurations x 6 pairs x 2 onsets = 384 runs.
name: los_axis_search_table4
base: ../table4_base.yaml
grid:
  controller.lookahead: [0, 0.5, 1, 2, 5, 10, 20, 40]
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [0.0, 20.0]}
