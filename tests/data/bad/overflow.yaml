# expect: trajectory.radius: number out of range (got 1e999
trajectory: {type: circle, radius: 1e999, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
