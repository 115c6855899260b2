# expect: no_such_reference.csv: cannot open the reference CSV (got no such file; expected an existing CSV file) [named by
trajectory: {type: csv, file: no_such_reference.csv}
simulation: {duration: 1, dt: 0.01}
