# expect: robot.roller_angles_deg.2: roller angle out of range (got 90; expected |gamma| < 90 degrees)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {roller_angles_deg: [45, -45, 90, -45]}
