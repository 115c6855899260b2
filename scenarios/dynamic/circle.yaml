# The fault study of the dynamic plant (results/dynamic/, docs/dynamics.md): the paper's Table 1 circle
# (configuration 4, L = 0.25 m, d = 0.1 m, 13 m at 0.2 m/s) at dt = 1 ms, on a 15 kg base whose wheels slip,
# driven by gear motors through 1 kHz PI loops. The run starts on the reference, at rest, so that the errors
# measure the fault (at 20 s), not the paper's initial offset. The sweeps vary the fault, the allocation and
# the plant's wheel radius.
name: dynamic_circle_study
robot:
  wheel_radius: 0.05        # a [m], the controller's model
  half_length: 0.25         # L [m]
  half_width: 0.10          # d [m]
  configuration: 4
  max_wheel_speed: 30.0     # omega_max [rad/s]: the command limit, below the motor's 32.7 rad/s free speed
plant:
  type: dynamic
  mass: 15.0                # m [kg]
  yaw_inertia: 0.36         # I_z [kg m^2]: a uniform 0.5 m x 0.2 m plate, m (l^2 + w^2) / 12
  wheel_radius: 0.05        # the wheels' true a [m]; the sweeps also run 0.051 (a 2 % mismatch)
faults:
  - {wheel: rear_left, health: 0.3, onset: 20.0}   # onset [s]; the sweeps replace it
controller:
  allocation: weighted_pinv
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: circle
  center: [0, 0]
  radius: 2.0690142601946393   # [m] = 13 / (2 pi)
  speed: 0.2                # [m/s]
  heading: fixed
simulation:
  dt: 0.001                 # [s]
  duration: 65.0            # [s]: one lap
