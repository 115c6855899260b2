# warn: simulation.duration: the run ends at 10 s, before the path does (at 14.5333 s)
trajectory: {type: waypoints, points: [[0, 0], [2, 0], [2, 2]], max_speed: 0.3, max_acceleration: 0.5, heading: tangent}
simulation: {duration: 10, dt: 0.01}
