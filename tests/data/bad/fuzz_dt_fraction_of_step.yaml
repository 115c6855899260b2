# expect: simulation.dt: duration / dt must be a whole number of steps
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 1e8, dt: 1.01}
