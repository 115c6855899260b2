# expect: simulation.duration: missing required key 'duration'
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {dt: 0.01}
