# expect: trajectory.blend_radius: the blend arcs do not fit: at points.1 and points.2 they need 3 m of a segment 2 m long (got 1.5 m; expected at most 1 m (the largest that fits))
trajectory: {type: waypoints, points: [[0, 0], [2, 0], [2, 2], [0, 2]], max_speed: 0.3, max_acceleration: 0.5, blend_radius: 1.5}
simulation: {duration: 30, dt: 0.01}
