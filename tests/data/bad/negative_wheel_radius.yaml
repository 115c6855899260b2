# expect: robot.wheel_radius: must be positive (got -0.05
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {wheel_radius: -0.05}
