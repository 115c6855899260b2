# Tables 1 (RMS) and 2 (mean): each actuator alone fails at 20 s, pinv and weighted_pinv: 8 runs.
name: paper_table12
base: table12_base.yaml
grid:
  controller.allocation: [pinv, weighted_pinv]
  faults: {wheels: [single], health: [0.0], onset: [20.0]}
