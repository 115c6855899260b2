# expect: fault_known_health_estimated.yaml:4:53: faults.0.known_health: the known health applies to health true or delayed; the estimator decides it (got health estimated; expected controller.health: true or delayed, or no known_health key)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: 2, health: 0.3, onset: 5, known_health: 0}
controller: {health: estimated}
sensors: {encoders: {noise: 0.01}}
simulation: {duration: 10, dt: 0.01, seed: 1}
