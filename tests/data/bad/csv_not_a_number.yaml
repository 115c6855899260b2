# expect: csv_not_a_number.csv:3:5: column y: not a number (got '0.5e'; expected a finite number [m])
trajectory: {type: csv, file: csv_not_a_number.csv}
simulation: {duration: 1, dt: 0.01}
