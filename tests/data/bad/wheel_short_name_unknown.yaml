# expect: faults.0.wheel: no such wheel (got FX; expected 1..4 or front_left, rear_left, rear_right, front_right (or FL, RL, RR, FR))
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: FX, health: 0, onset: 5}]
