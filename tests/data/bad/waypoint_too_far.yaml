# expect: trajectory.points.1: is too far from the origin: every length and time of the path must be finite (got [1e+155, 0]; expected |x|, |y| <= 1e+09 m)
# A segment longer than about 1e154 m made an infinite length: the reference never moved and every error was 0.
trajectory: {type: waypoints, points: [[0, 0], [1e155, 0]], max_speed: 1, max_acceleration: 1}
simulation: {duration: 10, dt: 0.01}
