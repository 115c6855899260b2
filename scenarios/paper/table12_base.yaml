# Tables 1-2 of the paper: one complete actuator failure at 20 s on a circle, configuration 4.
# Every value below is either fixed by the paper's text or a stated assumption (docs/paper-reproduction.md).
name: paper_table12
robot:
  wheel_radius: 0.05        # a [m]; assumption, and irrelevant: every error is independent of a
  half_length: 0.25         # L [m]; assumption, chosen by scripts/paper/paper.py search 1 (results/paper/search/table1.csv)
  half_width: 0.10          # d [m]; assumption, chosen by scripts/paper/paper.py search 1 (results/paper/search/table1.csv)
  configuration: 4          # paper: "wheel configuration-4"; preset mapping is the project's assumption
faults:
  - {wheel: 1, health: 0.0, onset: 20.0}   # paper: "fails after 20 seconds"; the sweep varies the wheel
controller:
  allocation: weighted_pinv # the sweep runs pinv and weighted_pinv
  gain: 2.0                 # paper: "The proportionality gain for both the cases is 2"
trajectory:
  type: circle              # paper: sinusoidal velocity, amplitude 0.2 m/s, 13 m covered
  center: [0, 0]            # assumption
  radius: 2.0690142601946393   # [m] = 13 / (2 pi): one lap of 13 m
  speed: 0.2                # [m/s]
  heading: fixed            # assumption, chosen by scripts/paper/paper.py search 1 (results/paper/search/table1.csv)
# Start off the circle (paper: "not positioned and oriented on the desired trajectory"). Offset
# e0 = (-0.09, +0.12) m chosen so the weighted rows give RMS 0.006 / 0.008 m and mean -0.001 / +0.001 m:
# with M = I the error decays as (1 - Kp dt)^k, RMS_i = |e0_i| sqrt(1 / ((1 - (1 - Kp dt)^2) (N + 1))).
# Heading offset 0.1 rad: assumption.
initial_pose: [2.159014260194639, -0.12, 0.1]
simulation:
  dt: 0.1                   # [s]; chosen so the weighted steady-state error is ~0.0005 m (paper), see docs
  duration: 65.0            # [s]: 13 m at 0.2 m/s
  integrator: euler         # as a MATLAB loop
  steady_window: 6.5        # [s]
