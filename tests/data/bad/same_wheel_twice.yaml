# expect: same_wheel_twice.yaml:4:22: faults.1.onset: events of one wheel must not overlap (got onset 0 s after step at 0 s
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 1}, {wheel: front_left, health: 0.5}]
