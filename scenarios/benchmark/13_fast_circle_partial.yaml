# A faster circle (0.5 m/s) with front_left at health 0.25: large commands, a weak wheel.
name: benchmark_fast_circle_partial
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 4          # rollers: front_left, rear_left at +45 deg; rear_right, front_right at -45 deg
faults:
  - {wheel: front_left, health: 0.25, onset: 10.0}   # onset [s]
controller:
  allocation: weighted_pinv   # the benchmark sets each method in turn
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: circle
  center: [0, 0]            # [m]
  radius: 2.0               # [m]
  speed: 0.5               # [m/s]
  heading: fixed
  heading_rad: 0.0
initial_pose: [2.0, 0.0, 0.0]   # on the path: the error is the fault's [m, m, rad]
simulation:
  dt: 0.001                 # [s]
  duration: 40.0            # [s]
  integrator: euler
