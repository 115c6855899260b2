# The dynamic plant (docs/dynamics.md) on a 2 m circle: a 15 kg base whose wheels slip, driven by gear motors
# through 1 kHz PI loops. Rear-left loses its motor power at 20 s and rolls freely; pinv keeps commanding it
# (weighted_pinv with health 0 assumes a wheel dragged in the least-squares sense: 5 x the RMS error here).
name: dynamic_circle
robot: {wheel_radius: 0.05, half_length: 0.30, half_width: 0.20, configuration: 1}
plant:
  type: dynamic
  mass: 15.0             # m [kg]
  friction: 0.7          # mu [-]
faults:
  - {wheel: rear_left, type: free_rolling, onset: 20.0}
controller: {allocation: pinv, gain: 2.0}
trajectory: {type: circle, center: [0, 0], radius: 2.0, speed: 0.2, heading: fixed, heading_rad: 0.0}
initial_pose: [2.05, -0.05, 0.05]
simulation: {dt: 0.001, duration: 60.0}
