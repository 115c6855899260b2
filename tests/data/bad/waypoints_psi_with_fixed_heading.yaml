# expect: trajectory.points.1: psi is only used with heading: waypoints (got a list of 3; expected [x m, y m])
trajectory: {type: waypoints, points: [[0, 0], [2, 0, 1.57]], max_speed: 0.3, max_acceleration: 0.5}
simulation: {duration: 30, dt: 0.01}
