# expect: robot.max_wheel_acceleration: wrong type; did you mean 'unlimited'? (got 'unlimted'
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {max_wheel_acceleration: unlimted}
