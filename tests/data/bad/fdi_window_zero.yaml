# expect: fdi_window_zero.yaml:4:67: controller.fdi.window: out of range (got 0 s; expected 0 < window <= the duration (10 s)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
sensors: {encoders: {noise: 0.05}}
controller: {health: estimated, fdi: {cusum_threshold: 7, window: 0}}
simulation: {duration: 10, dt: 0.01, seed: 1}
