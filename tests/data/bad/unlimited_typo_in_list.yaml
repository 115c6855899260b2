# expect: robot.max_wheel_speed.1: wrong type; did you mean 'unlimited'? (got 'unlimitd'
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {max_wheel_speed: [10, unlimitd, 10, 10]}
