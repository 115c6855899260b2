# No fault: a fault-tolerant method must not cost the healthy robot anything.
name: benchmark_no_fault
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 4          # rollers: front_left, rear_left at +45 deg; rear_right, front_right at -45 deg
faults: []
controller:
  allocation: weighted_pinv   # the benchmark sets each method in turn
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: circle
  center: [0, 0]            # [m]
  radius: 2.0               # [m]
  speed: 0.2               # [m/s]
  heading: fixed
  heading_rad: 0.0
initial_pose: [2.1, -0.1, 0.1]   # 0.14 m and 0.1 rad off the path: the start transient is what is measured
simulation:
  dt: 0.001                 # [s]
  duration: 40.0            # [s]
  integrator: euler
