# expect: :6:13: controller.unicycle: unicycle gains given, but the guidance is not unicycle
trajectory: {type: setpoint, target: [1, 1, 0]}
simulation: {duration: 10, dt: 0.01}
controller:
  guidance: auto
  unicycle: {k_x: 2}
