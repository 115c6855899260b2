# expect: robot.roller_angles_deg: roller layout is rank-deficient
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {roller_angles_deg: [45, 45, 45, 45]}
