# expect: unknown_key.yaml:4:1: controler: unknown key; did you mean 'controller'?
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controler: {gain: 2}
