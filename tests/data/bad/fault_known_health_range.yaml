# expect: fault_known_health_range.yaml:4:53: faults.0.known_health: health out of range; did you mean 0.3? (health is a fraction, not a percentage) (got 30; expected 0 <= health <= 1)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: 2, health: 0.3, onset: 5, known_health: 30}
simulation: {duration: 10, dt: 0.01}
