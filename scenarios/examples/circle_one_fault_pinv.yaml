# Circle tracking at 0.2 m/s; wheel 1 (front_left) fails completely at 20 s; the paper's FTC
# is switched off: plain pinv keeps the nominal allocation, so the error never settles.
name: circle_one_fault_pinv
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 4          # roller signs (+1, +1, -1, -1)
faults:
  - {wheel: front_left, health: 0.0, onset: 20.0}   # onset [s]
controller:
  allocation: pinv          # fault-unaware: keeps commanding the dead wheel
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: circle
  center: [0, 0]            # [m]
  radius: 2.0               # [m]
  speed: 0.2                # [m/s]
  heading: fixed
  heading_rad: 0.0
initial_pose: [2.1, -0.1, 0.1]   # starts off the circle: x [m], y [m], psi [rad]
simulation:
  dt: 0.001                 # [s]
  duration: 65.0            # [s], one lap
  integrator: euler
