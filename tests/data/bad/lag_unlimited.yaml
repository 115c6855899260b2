# expect: robot.motor_time_constant: wrong type (got 'unlimited'; expected a number [s] or a list of 4 (wheels 1..4))
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {motor_time_constant: unlimited}
