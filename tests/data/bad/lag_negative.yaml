# expect: robot.motor_time_constant: must not be negative (got -0.05
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {motor_time_constant: -0.05}
