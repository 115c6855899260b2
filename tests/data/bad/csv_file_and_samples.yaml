# expect: trajectory.file: give file or samples, not both
trajectory: {type: csv, file: x.csv, samples: [[0, 0, 0, 0], [1, 1, 0, 0]]}
simulation: {duration: 1, dt: 0.01}
