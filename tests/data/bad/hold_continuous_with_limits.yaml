# expect: controller.hold: continuous evaluation needs a fixed linear allocation per phase, but the motors have state (a wheel-speed or acceleration limit, or a motor time constant) (got continuous; expected zero_order, or no hold key (the default then is zero_order))
trajectory: {type: circle, radius: 2.0, speed: 0.2}
robot: {max_wheel_speed: 10}
controller: {hold: continuous}
simulation: {duration: 10, dt: 0.01, integrator: rk4}
