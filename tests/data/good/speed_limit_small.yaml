# warn: robot.max_wheel_speed.2: 0.5 rad/s is implausible for a mecanum robot (expected 1 .. 200 rad/s)
robot: {max_wheel_speed: [20, 20, 0.5, 20]}
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 2, dt: 0.01}
