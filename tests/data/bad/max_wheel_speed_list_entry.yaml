# expect: robot.max_wheel_speed.2: must be positive (got -3
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {max_wheel_speed: [20, 20, -3, 20]}
