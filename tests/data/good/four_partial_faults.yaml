# A partial fault on every wheel still leaves rank 3.
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 1, health: 0.5}, {wheel: 2, health: 0.5}, {wheel: 3, health: 0.5}, {wheel: 4, health: 0.01}]
