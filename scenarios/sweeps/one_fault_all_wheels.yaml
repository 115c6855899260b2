# Every fault combination (none, 4 single, 6 double) x configurations 1-4 x both allocations: 88 cases.
name: one_fault_all_wheels
base: ../examples/circle_one_fault_weighted.yaml
grid:
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [all], health: [0.0], onset: [20.0]}   # onset [s]
  controller.allocation: [pinv, weighted_pinv]
