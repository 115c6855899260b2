# 10,000,000 cases (5 gains x 2,000,000 seeds), for the lazy grid: listing one case must not expand the grid.
name: bench_10M
base: ../scenarios/examples/circle_one_fault_weighted.yaml
grid:
  controller.gain: [1, 2, 3, 4, 5]
  seed: {count: 2000000}
