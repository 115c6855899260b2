# Table 1's search widened (scripts/paper/paper.py search 1wide): L 0.1..0.8 m and d 0.02..0.8 m, to test
# whether the optimum of search 1 (d = 0.10 m, its grid's edge) is interior. 2 x 11 x 13 x 4 = 1144 runs.
name: search_table1wide
base: ../table12_base.yaml
grid:
  trajectory.heading: [fixed, tangent]
  robot.half_length: [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6, 0.8]
  robot.half_width: [0.02, 0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.6, 0.8]
  controller.allocation: [pinv]
  faults: {wheels: [single], health: [0.0], onset: [20.0]}
