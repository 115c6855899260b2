# Monte Carlo of the health the controller knows: true (the paper's), delayed by 0.5 s, and estimated by the
# fault detector from the encoders (2048 counts, sigma 0.05 rad/s), for every single complete fault on the circle, at an
# onset drawn uniformly from 15..45 s by each seed: 4 wheels x 3 modes x 100 seeds = 1200 runs. groups.csv
# holds the statistics over the seeds.
name: fdi_monte_carlo
base: ../examples/circle_one_fault_estimated.yaml
grid:
  faults: {wheels: [single], health: [0.0], onset: [{uniform: [15.0, 45.0]}]}   # onset [s]
  controller.health: [true, delayed, estimated]
  controller.detection_delay: [0.5]   # [s]; used by delayed only (a warning says so for the others)
  seed: {count: 100, first: 1}
