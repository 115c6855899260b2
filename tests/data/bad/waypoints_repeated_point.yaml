# expect: trajectory.points.2: repeats the waypoint before it: a segment of zero length (got [2, 0]; expected a point different from points.1)
trajectory: {type: waypoints, points: [[0, 0], [2, 0], [2, 0], [0, 2]], max_speed: 0.3, max_acceleration: 0.5}
simulation: {duration: 30, dt: 0.01}
