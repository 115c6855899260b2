# Set-point control with two dead wheels, with the controller that treats the degraded robot as a unicycle
# (guidance: unicycle, docs/two-fault-control.md). The Table 3 platform and start, a target 3 m away.
# With rear_left and rear_right dead (configuration 1) the virtual axle point is (-(L - d), 0) = (-0.15, 0) m:
# the centre is a look-ahead point and is driven straight at the target; the yaw rate follows from the
# constraint. Compare: the same case with guidance: auto (line of sight), scenarios/sweeps/two_fault_setpoint.yaml.
name: setpoint_two_faults_unicycle
robot: {wheel_radius: 0.05, half_length: 0.25, half_width: 0.10, configuration: 1}
faults:
  - {wheel: rear_left, health: 0.0, onset: 0.0}
  - {wheel: rear_right, health: 0.0, onset: 0.0}
controller:
  allocation: weighted_pinv
  gain: 2.0                 # Kp [1/s]: the centre law uses its x and y components
  guidance: unicycle         # every unicycle gain at its default (docs/two-fault-control.md)
trajectory: {type: setpoint, target: [2.4, 1.8, 0.0]}   # x [m], y [m], psi [rad]: 3 m from the start
initial_pose: [0.0, 0.0, 0.0]
simulation: {dt: 0.1, duration: 30.0, integrator: euler}
