# expect: trajectory.radius: must be positive (got 0
trajectory: {type: circle, radius: 0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
