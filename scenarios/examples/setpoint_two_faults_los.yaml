# Set-point control with two dead wheels (rear_left and rear_right): the platform is under-actuated
# (rank(B Hhat) = 2), so guidance: auto switches to line-of-sight heading, psi_LOS = atan2(y_d - y, x_d - x),
# and the least-squares pseudo-inverse of eq. (16) drives the two front wheels.
name: setpoint_two_faults_los
robot: {wheel_radius: 0.05, half_length: 0.30, half_width: 0.20, configuration: 1}
faults:
  - {wheel: rear_left, health: 0.0, onset: 0.0}
  - {wheel: rear_right, health: 0.0, onset: 0.0}
controller: {allocation: weighted_pinv, gain: 2.0, guidance: auto}
trajectory: {type: setpoint, target: [2.0, 1.0, 0.0]}   # x [m], y [m], psi [rad]
initial_pose: [0.0, 0.0, 0.0]
simulation: {dt: 0.01, duration: 60.0, integrator: euler}
