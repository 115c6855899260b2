# expect: :4:45: controller.desaturation: desaturation applies to the linear methods pinv, weighted_pinv and column_removal only; wls respects the limits itself
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {allocation: wls, desaturation: scale}
robot: {max_wheel_speed: 10}
