# Allocation under wheel-speed limits (docs/allocation.md): wheel-speed limit {unlimited, 20, 10} rad/s x every
# fault set (none, the 4 single and the 6 double faults, complete, from 20 s) x 7 allocation methods = 231 cases,
# on the circle of the examples (radius 2 m at 0.2 m/s, configuration 4, Kp = 2/s, 65 s at dt = 1 ms).
name: allocation_under_limits
base: ../examples/circle_one_fault_weighted.yaml
grid:
  robot.max_wheel_speed: [unlimited, 20, 10]   # omega_max [rad/s], every wheel
  faults: {wheels: [all], health: [0.0], onset: [20.0]}   # onset [s]
  controller:
    - {allocation: pinv, gain: 2.0}
    - {allocation: pinv, desaturation: scale, gain: 2.0}
    - {allocation: weighted_pinv, gain: 2.0}
    - {allocation: weighted_pinv, desaturation: scale, gain: 2.0}
    - {allocation: cgi, gain: 2.0}
    - {allocation: wls, gain: 2.0}
    - {allocation: direct, gain: 2.0}
