# expect: duplicate_key.yaml:4:1: simulation: duplicate key
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
simulation: {duration: 20}
