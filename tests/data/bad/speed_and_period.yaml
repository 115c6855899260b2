# expect: trajectory.speed: give speed or period, not both
trajectory: {type: circle, radius: 2, speed: 0.2, period: 60}
simulation: {duration: 10, dt: 0.01}
