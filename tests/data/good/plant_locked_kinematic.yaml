# A locked wheel in the kinematic plant is a wheel stuck at 0 rad/s; the dynamic plant brakes it (docs/dynamics.md).
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults: [{wheel: 2, type: locked, onset: 1}]
simulation: {duration: 2, dt: 0.01}
