# expect: simulation.dt: must be positive (got 0; expected a number > 0)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0}
