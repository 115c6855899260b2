# expect: fdi_window_longer_than_run.yaml:4:47: controller.fdi.window: out of range (got 12 s; expected 0 < window <= the duration (10 s)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
sensors: {encoders: {noise: 0.05}}
controller: {health: estimated, fdi: {window: 12}}
simulation: {duration: 10, dt: 0.01, seed: 1}
