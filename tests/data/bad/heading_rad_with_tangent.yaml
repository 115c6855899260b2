# expect: trajectory.heading_rad: heading_rad is only used with heading: fixed
trajectory: {type: circle, radius: 2, speed: 0.2, heading: tangent, heading_rad: 1}
simulation: {duration: 10, dt: 0.01}
