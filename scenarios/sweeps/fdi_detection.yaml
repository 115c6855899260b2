# Detection and estimation: a complete or partial step fault on each wheel at 20 s of the circle, with the
# health estimated from noisy encoders; the runs end 1.5 s after the onset. 4 x 3 x 100 seeds = 1200 runs.
name: fdi_detection
base: ../examples/circle_one_fault_estimated.yaml
grid:
  faults: {wheels: [single], health: [0.0, 0.3, 0.7], onset: [20.0]}   # onset [s]
  simulation.duration: [21.5]   # [s]
  seed: {count: 100, first: 1}
