# expect: controller.gain: not a number (got .nan
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {gain: .nan}
