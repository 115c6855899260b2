# expect: faults.1.onset: two events of one wheel take effect at the same step, so the earlier would never act (got onset 5e-04 s and the previous event's 1e-04 s, with dt 0.001 s; expected onset after the step at which the previous event acts: > 0.001 s)
trajectory: {type: circle, radius: 1.0, speed: 0.2}
faults: [{wheel: 1, health: 0.5, onset: 0.0001}, {wheel: 1, health: 0, onset: 0.0005}]
simulation: {duration: 1, dt: 0.001}
