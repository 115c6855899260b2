# expect: controller.gain.2: must be positive (got -1
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {gain: [2, 2, -1]}
