# A reference read from a CSV file (csv_reference.csv, next to this file): an S-curve sampled once a
# second, interpolated with a natural cubic spline. Wheel 2 (rear_left) fails completely at 15 s.
name: csv_reference
robot:
  wheel_radius: 0.05        # a [m]
  half_length: 0.30         # L [m]
  half_width: 0.20          # d [m]
  configuration: 1
faults:
  - {wheel: RL, health: 0.0, onset: 15.0}   # onset [s]
controller:
  allocation: weighted_pinv
  gain: 2.0                 # Kp [1/s]
trajectory:
  type: csv
  file: csv_reference.csv   # columns t, x, y, psi; relative to this file
  interpolation: cubic      # linear | cubic (natural spline)
simulation:
  dt: 0.001                 # [s]
  duration: 40.0            # [s], the last sample
  integrator: euler
