# expect: seed_quoted.yaml:3:44: simulation.seed: wrong type: a quoted string (got '7'; expected an unsigned 64-bit integer
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01, seed: "7"}
