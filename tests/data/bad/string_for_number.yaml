# expect: string_for_number.yaml:3:18: simulation.dt: wrong type (got 'fast'; expected a number)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {dt: fast, duration: 10}
