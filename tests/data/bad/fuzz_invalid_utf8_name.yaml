# expect: name: not valid UTF-8
# Circle tracking with every wheel healthy: the error decays as exp(-Kp t) from the offset start.
name: circle_no_faultð
robot: {wheel_radius: 0.05, half_length: 0.30, half_width: 0.20, configuration: 4}
faults: []
controller: {allocation: pinv, gain: 2.0}
trajectory: {type: circle, center: [0, 0], radius: 2.0, speed: 0.2}
initial_pose: [2.1, -0.1, 0.1]   # x [m], y [m], psi [rad]
simulation: {dt: 0.001, duration: 65.0, integrator: euler}
