# expect: faults.0.wheel: no such wheel (got frontleft;
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: frontleft}]
