# expect: faults.1.wheel: the same wheel appears twice in faults (got front_left
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 1}, {wheel: front_left, health: 0.5}]
