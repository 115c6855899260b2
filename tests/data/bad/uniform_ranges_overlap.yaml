# expect: uniform_ranges_overlap.yaml:5:36: faults.1.onset: events of one wheel must not overlap (got onset 20 s after step at 25 s
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: 2, health: 0.5, onset: {uniform: [10, 25]}}
  - {wheel: 2, health: 0.0, onset: {uniform: [20, 30]}}
simulation: {duration: 40, dt: 0.01}
