# expect: robot.configuration: unknown configuration preset (got 5
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {configuration: 5}
