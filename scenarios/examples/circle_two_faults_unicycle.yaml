# Circle tracking with two wheels failing at 20 s (front_left and rear_right: only the secondary diagonal
# drives), guidance: unicycle (docs/two-fault-control.md). In configuration 2, the common layout, this pair's
# virtual axle is the centre, so a Kanayama law tracks the circle with the achievable forward axis at 45
# degrees; the unicycle heading is not the reference heading, and the heading error is not tracked.
name: circle_two_faults_unicycle
robot: {wheel_radius: 0.05, half_length: 0.25, half_width: 0.10, configuration: 2}
faults:
  - {wheel: front_left, health: 0.0, onset: 20.0}   # onset [s]
  - {wheel: rear_right, health: 0.0, onset: 20.0}
controller: {allocation: weighted_pinv, gain: 2.0, guidance: unicycle}
trajectory: {type: circle, center: [0, 0], radius: 2.0690142601946393, speed: 0.2, heading: fixed}
initial_pose: [2.159014260194639, -0.12, 0.1]
simulation: {dt: 0.1, duration: 65.0, integrator: euler}
