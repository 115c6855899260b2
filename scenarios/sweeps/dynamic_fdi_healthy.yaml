# False alarms on the dynamic plant: 100 healthy 60-s runs of scenarios/dynamic/circle_estimated.yaml (4096-tick
# encoders, motor currents, a 2 % wheel-radius mismatch), the detector listening throughout.
name: dynamic_fdi_healthy
base: ../dynamic/circle_estimated.yaml
grid:
  faults: {wheels: [none]}
  simulation.duration: [60.0]   # [s]
  seed: {count: 100, first: 1}
