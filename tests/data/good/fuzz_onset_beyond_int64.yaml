# warn: faults.0.onset: onset 2.2e+60 s is after the end of the run (10 s); this fault never acts
# Found by fuzzing (sweep target): onset / dt = 2.2e62 overflowed the sample index (undefined behaviour).
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 2, onset: 2.2e60}]
