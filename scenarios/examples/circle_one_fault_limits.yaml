# The one-fault circle of circle_one_fault_weighted.yaml on wheels a real robot could have: 10 rad/s top speed,
# 0.05 s motor lag and 100 rad/s^2 acceleration (a goBILDA-class wheel slowed down), with the limit-aware
# weighted least-squares allocation (docs/allocation.md). Wheel 1 fails completely at 20 s.
name: circle_one_fault_limits
robot:
  wheel_radius: 0.05            # a [m]
  half_length: 0.30             # L [m]
  half_width: 0.20              # d [m]
  configuration: 4
  max_wheel_speed: 10           # omega_max [rad/s], every wheel (or a list of 4)
  max_wheel_acceleration: 100   # [rad/s^2]; binds for a few tens of ms in this run
  motor_time_constant: 0.05     # tau [s]
faults:
  - {wheel: front_left, health: 0.0, onset: 20.0}   # onset [s]
controller:
  allocation: wls               # or pinv, weighted_pinv (with desaturation: scale), cgi, direct
  gain: 2.0                     # Kp [1/s]
trajectory:
  type: circle
  center: [0, 0]                # [m]
  radius: 2.0                   # [m]
  speed: 0.2                    # [m/s]
initial_pose: [2.1, -0.1, 0.1]  # x [m], y [m], psi [rad]
simulation:
  dt: 0.001                     # [s]
  duration: 65.0                # [s]
