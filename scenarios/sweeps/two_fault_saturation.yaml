# Two failed wheels, set-point at 10 rad/s wheel-speed limits (docs/two-fault-control.md): the set-point sweep
# with robot.max_wheel_speed = 10 rad/s (0.5 m/s at the rim of a 0.05 m wheel) = 48 cases.
name: two_fault_saturation
base: ../examples/setpoint_two_faults_unicycle.yaml
grid:
  robot.max_wheel_speed: [10]   # omega_max [rad/s], every wheel
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [0.0]}
  controller.guidance: [auto, unicycle]
