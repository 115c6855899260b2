# Partial faults: each wheel alone at health 0, 0.25, 0.5, 0.75, with an inline base scenario.
name: partial_faults
base:
  robot: {configuration: 4}
  controller: {gain: 2.0}
  trajectory: {type: circle, radius: 2.0, speed: 0.2}
  initial_pose: [2.1, -0.1, 0.1]
  simulation: {dt: 0.001, duration: 65.0}
grid:
  faults: {wheels: [single], health: [0.0, 0.25, 0.5, 0.75], onset: [20.0]}
  controller.allocation: [pinv, weighted_pinv]
