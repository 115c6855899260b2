# An ideal encoder (ticks_per_revolution: none) with noise: the detector's window is then one sample.
trajectory: {type: circle, radius: 2.0, speed: 0.2}
sensors: {encoders: {noise: 0.05, ticks_per_revolution: none}}
faults: [{wheel: front_left, health: 0, onset: 2}]
controller: {allocation: weighted_pinv, health: estimated}
simulation: {duration: 4, dt: 0.001, seed: 3}
