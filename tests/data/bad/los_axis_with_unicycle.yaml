# expect: :4:44: controller.los_axis: los_axis applies to line-of-sight guidance only
trajectory: {type: setpoint, target: [1, 1, 0]}
simulation: {duration: 10, dt: 0.01}
controller: {guidance: unicycle, los_axis: forward}
