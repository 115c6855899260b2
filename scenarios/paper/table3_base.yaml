# Table 3 of the paper: two failed actuators, set-point control from (0, 0) with line-of-sight guidance
# and the least-squares pseudo-inverse (weighted_pinv, guidance auto). Assumptions: docs/paper-reproduction.md.
name: paper_table3
robot:
  wheel_radius: 0.05        # a [m]; irrelevant to the errors
  half_length: 0.25         # L [m]; same platform as Tables 1-2
  half_width: 0.10          # d [m]
  configuration: 1          # the sweep runs 1-4
faults:                     # both wheels fail from the start; the sweep runs the 6 pairs
  - {wheel: 2, health: 0.0, onset: 0.0}
  - {wheel: 3, health: 0.0, onset: 0.0}
controller:
  allocation: weighted_pinv # with two dead wheels: (B H)^+ = least-squares left inverse, eq. (16)
  gain: 2.0                 # paper: "The proportionality gain is 2 for all the cases"
  guidance: auto            # LOS while under-actuated
trajectory:
  type: setpoint
  target: [3.0, 3.0, 0.0]   # assumption (the paper's set-point was lost), chosen by scripts/paper/paper.py search 3 (results/paper/search/table3.csv)
initial_pose: [0.0, 0.0, 0.0]   # paper: "The initial position of the mobile robot was (0,0)"
simulation:
  dt: 0.1                   # [s]; as Tables 1-2
  duration: 5.0             # [s]; assumption, chosen by scripts/paper/paper.py search 3 (results/paper/search/table3.csv)
  integrator: euler
