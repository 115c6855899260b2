# A 2 m square through waypoints (corners, stops) with rear_right at health 0.3 from 10 s.
name: benchmark_waypoints
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 4          # rollers: front_left, rear_left at +45 deg; rear_right, front_right at -45 deg
faults:
  - {wheel: rear_right, health: 0.3, onset: 10.0}   # onset [s]
controller:
  allocation: weighted_pinv   # the benchmark sets each method in turn
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: waypoints
  points: [[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]   # [x m, y m]
  max_speed: 0.3            # [m/s]
  max_acceleration: 0.5     # [m/s^2]
  heading: fixed
  heading_rad: 0.0
simulation:
  dt: 0.001                 # [s]
  duration: 32.0            # [s]; the path ends at 29.067 s
  integrator: euler
