# Integers and exponents where numbers are expected.
trajectory: {type: line, velocity: [1e-1, 0], heading: tangent}
simulation: {duration: 10, dt: 1e-2, integrator: rk4}
initial_pose: [+0.1, -0, 0]
