# The one-fault circle of circle_one_fault_weighted.yaml, with active fault tolerance: the controller does not
# know the health. Wheel encoders of 2048 counts per revolution (the default), read at 1 kHz, with 0.05 rad/s of
# noise feed a per-wheel CUSUM detector, over windows of 11 ms, and a least-squares health estimate (docs/fdi.md);
# on the alarm the allocator re-plans with the estimate.
name: circle_one_fault_estimated
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 4
faults:
  - {wheel: front_left, health: 0.0, onset: 20.0}   # onset [s]
controller:
  allocation: weighted_pinv
  gain: 2.0                 # Kp [1/s]
  health: estimated         # or true (the paper's), delayed (with detection_delay [s])
sensors:
  encoders: {noise: 0.05, ticks_per_revolution: 2048}   # sigma_enc [rad/s]; counts per wheel revolution
trajectory:
  type: circle
  center: [0, 0]            # [m]
  radius: 2.0               # [m]
  speed: 0.2                # [m/s]
  heading: fixed
  heading_rad: 0.0
initial_pose: [2.1, -0.1, 0.1]   # x [m], y [m], psi [rad]
simulation:
  dt: 0.001                 # [s]
  duration: 65.0            # [s]
  integrator: euler
  seed: 1                   # every random stream derives from it
