# A 2 m x 2 m square at 0.3 m/s, stopping at each corner; wheel 3 (rear_right) drops to 30 % health at
# 10 s, and the weighted pseudo-inverse, which knows the health, re-allocates (docs/trajectories.md).
name: square_waypoints
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 1
faults:
  - {wheel: RR, health: 0.3, onset: 10.0}   # onset [s]
controller:
  allocation: weighted_pinv
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: waypoints
  points: [[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]   # [x m, y m]
  max_speed: 0.3            # [m/s]
  max_acceleration: 0.5     # [m/s^2]; each side takes 2/0.3 + 0.3/0.5 = 7.267 s
  heading: fixed
  heading_rad: 0.0
simulation:
  dt: 0.001                 # [s]
  duration: 30.0            # [s]; the path ends at 29.067 s
  integrator: euler
