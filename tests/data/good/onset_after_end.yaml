# warn: faults.0.onset: onset 50 s is after the end of the run (10 s); this fault never acts
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 2, onset: 50}]
