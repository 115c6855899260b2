# Wheel names in any case, with '-' or a space for '_'.
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: front-left, health: 0.5, onset: 1}
  - {wheel: Rear Right, health: 0.5, onset: 1}
simulation: {duration: 2, dt: 0.01}
