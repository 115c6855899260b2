# warn: controller.lookahead: applies to line-of-sight guidance only; unused with guidance unicycle
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 1, onset: 5}, {wheel: 3, onset: 5}]
controller: {guidance: unicycle, lookahead: 1.0}
