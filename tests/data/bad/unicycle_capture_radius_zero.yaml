# expect: :7:30: controller.unicycle.capture_radius: must be positive (got 0
trajectory: {type: setpoint, target: [1, 1, 0]}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 1}, {wheel: 3}]
controller:
  guidance: unicycle
  unicycle: {capture_radius: 0}
