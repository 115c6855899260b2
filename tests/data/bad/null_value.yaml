# expect: null_value.yaml:4:20: controller.gain: empty value (got nothing; expected a value, or no gain key for the default)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {gain: ~}
