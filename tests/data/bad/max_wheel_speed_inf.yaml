# expect: robot.max_wheel_speed: wrong type; write unlimited for no limit (got '.inf'; expected a number [rad/s] or a list of 4 (wheels 1..4), or unlimited)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {max_wheel_speed: .inf}
