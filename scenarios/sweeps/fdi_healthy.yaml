# False alarms: 100 healthy 60-s runs of the circle with the fault detector listening to noisy encoders.
name: fdi_healthy
base: ../examples/circle_one_fault_estimated.yaml
grid:
  faults: {wheels: [none]}
  simulation.duration: [60.0]   # [s]
  seed: {count: 100, first: 1}
