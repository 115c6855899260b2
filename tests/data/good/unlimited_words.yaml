# warn: controller.desaturation: has no effect without robot.max_wheel_speed
# unlimited is accepted where a limit may be absent; desaturation with a linear method.
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 5, dt: 0.01}
robot: {max_wheel_speed: unlimited, max_wheel_acceleration: [unlimited, 100, 100, 100]}
controller: {allocation: pinv, desaturation: scale}
