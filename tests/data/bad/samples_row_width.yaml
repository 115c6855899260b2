# expect: trajectory.samples.1: wrong type or length (got a list of 5; expected a row of 4 numbers, like the first)
trajectory: {type: csv, samples: [[0, 0, 0, 0], [1, 1, 0, 0, 0]]}
simulation: {duration: 1, dt: 0.01}
