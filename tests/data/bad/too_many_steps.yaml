# expect: simulation.duration: too many steps (got 1e+10 steps; expected duration / dt <= 1000000000)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 1e8, dt: 0.01}
