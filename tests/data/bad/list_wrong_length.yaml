# expect: initial_pose: wrong type or length (got a list of 2; expected [x m, y m, psi rad])
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
initial_pose: [1, 2]
