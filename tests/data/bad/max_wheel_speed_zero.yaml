# expect: :4:26: robot.max_wheel_speed: must be positive (got 0; expected a number > 0 [per wheel], or unlimited)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {max_wheel_speed: 0}
