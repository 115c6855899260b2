# warn: robot.max_wheel_speed: 3000 rad/s is implausible for a mecanum robot (expected 1 .. 200 rad/s); is it in rpm? 3000 rpm = 314.2 rad/s (the key is in rad/s)
robot: {max_wheel_speed: 3000}
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 2, dt: 0.01}
