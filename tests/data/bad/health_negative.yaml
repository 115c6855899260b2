# expect: faults.0.health: health out of range (got -0.1
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 1, health: -0.1}]
