# warn: robot.motor_time_constant: 50 s is implausible for a mecanum robot (expected 0.001 .. 1 s); did you mean 0.05 (50 ms)?
robot: {motor_time_constant: 50}
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 2, dt: 0.01}
