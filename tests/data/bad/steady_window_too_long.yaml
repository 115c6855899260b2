# expect: simulation.steady_window: longer than the run (got 20
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01, steady_window: 20}
