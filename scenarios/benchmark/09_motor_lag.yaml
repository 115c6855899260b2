# Motors with a 0.05 s lag and 100 rad/s^2: the command is not what the wheel does at once.
name: benchmark_motor_lag
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 4          # rollers: front_left, rear_left at +45 deg; rear_right, front_right at -45 deg
  max_wheel_speed: 20       # omega_max [rad/s]
  max_wheel_acceleration: 100   # [rad/s^2]
  motor_time_constant: 0.05     # [s]
faults:
  - {wheel: front_left, health: 0.0, onset: 10.0}   # onset [s]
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
initial_pose: [2.0, 0.0, 0.0]   # on the path: the error is the fault's [m, m, rad]
simulation:
  dt: 0.001                 # [s]
  duration: 40.0            # [s]
  integrator: euler
