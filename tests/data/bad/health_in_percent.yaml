# expect: faults.0.health: health out of range; did you mean 0.3? (health is a fraction, not a percentage) (got 30; expected 0 <= health <= 1)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: FL, health: 30, onset: 5}]
