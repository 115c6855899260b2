# expect: controller.hold: unknown value
trajectory: {type: circle, radius: 2.0, speed: 0.2}
controller: {hold: zoh}
simulation: {duration: 10, dt: 0.01}
