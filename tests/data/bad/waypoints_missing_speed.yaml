# expect: trajectory.max_speed: missing required key 'max_speed' (expected max_speed [m/s] > 0)
trajectory: {type: waypoints, points: [[0, 0], [2, 0]], max_acceleration: 0.5}
simulation: {duration: 30, dt: 0.01}
