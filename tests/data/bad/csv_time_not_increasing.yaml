# expect: csv_time_not_increasing.csv:4:1: column t: does not increase (got 1 s after 1 s on line 3; expected strictly increasing times) [named by
trajectory: {type: csv, file: csv_time_not_increasing.csv, interpolation: cubic}
simulation: {duration: 1, dt: 0.01}
