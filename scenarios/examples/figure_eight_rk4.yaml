# A figure eight with the heading along the path, integrated with classical RK4; wheel 3 (rear_right)
# drops to 40 % health at 30 s and the FTC compensates.
name: figure_eight_rk4
robot: {wheel_radius: 0.05, half_length: 0.30, half_width: 0.20, configuration: 2}
faults:
  - {wheel: rear_right, health: 0.4, onset: 30.0}   # onset [s]
controller: {allocation: weighted_pinv, gain: [2.0, 2.0, 3.0]}   # Kp diag [1/s]
trajectory:
  type: figure_eight
  center: [0, 0]        # [m]
  amplitude: [2.0, 1.0] # ax, ay [m]
  period: 60.0          # [s]
  heading: tangent
initial_pose: [0.1, -0.1, 0.3]
simulation: {dt: 0.01, duration: 120.0, integrator: rk4}
