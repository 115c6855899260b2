# warn: robot.max_wheel_acceleration: 50000 rad/s^2 is implausible for a mecanum robot (expected 1 .. 10000 rad/s^2)
robot: {max_wheel_acceleration: 50000}
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 2, dt: 0.01}
