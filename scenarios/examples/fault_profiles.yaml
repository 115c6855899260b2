# Fault profiles on the circle: wheel 2 degrades along a ramp and later dies, wheel 3 cuts out intermittently
# for 5 s, and wheel 4 sticks at 2 rad/s for 3 s, all detected from noisy, quantised encoders and a noisy pose.
name: fault_profiles
robot: {wheel_radius: 0.05, half_length: 0.30, half_width: 0.20, configuration: 4}
faults:
  - {wheel: rear_left, type: ramp, health: 0.5, onset: 10.0, duration: 2.0}   # 1 -> 0.5 over 10..12 s
  - {wheel: rear_left, health: 0.0, onset: 40.0}                              # then dead
  - {wheel: rear_right, type: intermittent, health: 0.2, onset: 20.0, period: 1.0, duty: 0.3}
  - {wheel: rear_right, health: 1.0, onset: 25.0}                             # the contact recovers
  - {wheel: front_right, type: stuck, speed: 2.0, onset: 30.0}                # [rad/s]
  - {wheel: front_right, health: 1.0, onset: 33.0}
controller: {allocation: weighted_pinv, gain: 2.0, health: estimated}
sensors:
  encoders: {noise: 0.05, ticks_per_revolution: 65536}   # [rad/s]
  pose: {noise_xy: 0.0005, noise_psi: 0.001}              # [m], [rad]
trajectory: {type: circle, center: [0, 0], radius: 2.0, speed: 0.2, heading: fixed, heading_rad: 0.0}
initial_pose: [2.1, -0.1, 0.1]
simulation: {dt: 0.001, duration: 65.0, integrator: euler, seed: 7}
