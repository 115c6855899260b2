# warn: trajectory.file: psi changes by -6.2 rad from t = 1 s to t = 2 s (csv_wrapped_heading.csv line 4)
trajectory: {type: csv, file: csv_wrapped_heading.csv}
simulation: {duration: 3, dt: 0.01}
