# expect: intermittent_duty.yaml:4:78: faults.0.duty: duty out of range (got 1.5; expected 0 < duty < 1)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: 2, type: intermittent, health: 0.2, onset: 1, period: 1.0, duty: 1.5}
simulation: {duration: 10, dt: 0.01}
