# Roller angles instead of a preset, and a diagonal gain.
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
robot: {roller_angles_deg: [30, -60, 30, -60]}
controller: {gain: [1, 2, 3]}
