# 200 cases for the --jobs scaling figure: 25 partial-fault healths x 4 wheels x 2 allocations,
# each 65,000 Euler steps (dt 0.001 s).
name: bench_200
base: ../scenarios/examples/circle_one_fault_weighted.yaml
grid:
  faults: {wheels: [single], health: [0.0, 0.04, 0.08, 0.12, 0.16, 0.2, 0.24, 0.28, 0.32, 0.36, 0.4, 0.44, 0.48, 0.52, 0.56, 0.6, 0.64, 0.68, 0.72, 0.76, 0.8, 0.84, 0.88, 0.92, 0.96], onset: [20.0]}
  controller.allocation: [pinv, weighted_pinv]
