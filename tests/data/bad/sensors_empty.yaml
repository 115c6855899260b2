# expect: sensors_empty.yaml:4:1: sensors: empty sensors section (got nothing; expected a mapping; sensors: {} for the default encoders
trajectory: {type: circle, radius: 2.0, speed: 0.2}
sensors:
simulation: {duration: 10, dt: 0.01}
