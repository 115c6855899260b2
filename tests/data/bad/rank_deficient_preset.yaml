# expect: robot.configuration: roller layout is rank-deficient
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {configuration: 1, half_length: 0.2, half_width: 0.2}
