# expect: null_section.yaml:4:1: faults: empty value (got nothing; expected a value, or no faults key for the default)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults:
