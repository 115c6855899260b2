# expect: simulation.duration: infinite (got .inf
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: .inf}
