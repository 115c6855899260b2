# expect: encoder_ticks_zero.yaml:3:57: sensors.encoders.ticks_per_revolution: must be positive (got 0; expected an integer >= 1, or none for no quantisation (default 2048))
trajectory: {type: circle, radius: 2.0, speed: 0.2}
sensors: {encoders: {noise: 0.05, ticks_per_revolution: 0}}
controller: {health: estimated}
simulation: {duration: 10, dt: 0.01, seed: 1}
