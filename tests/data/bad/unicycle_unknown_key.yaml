# expect: controller.unicycle.k_theeta: unknown key; did you mean 'k_theta'?
trajectory: {type: setpoint, target: [1, 1, 0]}
simulation: {duration: 10, dt: 0.01}
controller:
  guidance: unicycle
  unicycle: {k_theeta: 2}
