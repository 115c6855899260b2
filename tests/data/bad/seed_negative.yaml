# expect: seed_negative.yaml:3:44: simulation.seed: not an unsigned integer (got '-3'; expected an unsigned 64-bit integer
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01, seed: -3}
