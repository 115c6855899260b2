# expect: csv_unknown_column.csv:1:7: unknown column
trajectory: {type: csv, file: csv_unknown_column.csv}
simulation: {duration: 1, dt: 0.01}
