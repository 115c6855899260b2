# expect: faults: fewer than two working wheels
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 1}, {wheel: 2}, {wheel: 3}]
