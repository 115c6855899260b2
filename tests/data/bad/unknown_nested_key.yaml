# expect: robot.half_lenght: unknown key; did you mean 'half_length'?
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {half_lenght: 0.3}
