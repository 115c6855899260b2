# The fault study of the dynamic plant (results/dynamic/, docs/dynamics.md) on a path with corners: the 2 m
# square of scenarios/examples/square_waypoints.yaml (0.3 m/s, 0.5 m/s^2, a stop at each corner) with the
# geometry and plant of circle.yaml; the fault at 10 s, on the second side.
name: dynamic_square_study
robot:
  wheel_radius: 0.05        # a [m], the controller's model
  half_length: 0.25         # L [m]
  half_width: 0.10          # d [m]
  configuration: 4
  max_wheel_speed: 30.0     # omega_max [rad/s]: the command limit, below the motor's 32.7 rad/s free speed
plant:
  type: dynamic
  mass: 15.0                # m [kg]
  yaw_inertia: 0.36         # I_z [kg m^2]: a uniform 0.5 m x 0.2 m plate
  wheel_radius: 0.05        # the wheels' true a [m]; the sweeps also run 0.051 (a 2 % mismatch)
faults:
  - {wheel: rear_left, health: 0.3, onset: 10.0}   # onset [s]; the sweeps replace it
controller:
  allocation: weighted_pinv
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: waypoints
  points: [[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]   # [x m, y m]
  max_speed: 0.3            # [m/s]
  max_acceleration: 0.5     # [m/s^2]; each side takes 7.267 s, the path ends at 29.067 s
  heading: fixed
  heading_rad: 0.0
simulation:
  dt: 0.001                 # [s]
  duration: 30.0            # [s]
