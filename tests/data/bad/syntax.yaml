# expect: syntax.yaml:5:1: YAML syntax error: end of map flow not found
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10

