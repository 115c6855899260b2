# expect: ramp_overlap.yaml:5:36: faults.1.onset: events of one wheel must not overlap (got onset 2 s after ramp at 1 s; expected onset >= 3 s
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: 2, type: ramp, health: 0.5, onset: 1, duration: 2}
  - {wheel: 2, health: 0.0, onset: 2}
simulation: {duration: 10, dt: 0.01}
