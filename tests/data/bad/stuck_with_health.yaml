# expect: stuck_with_health.yaml:4:37: faults.0.health: 'health' does not apply to a stuck fault (got 0.5; expected no health with type stuck
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: 2, type: stuck, health: 0.5, speed: 1.0}
simulation: {duration: 10, dt: 0.01}
