# Every actuator key, per-wheel lists and the wls settings.
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 5, dt: 0.01, integrator: rk4}
robot: {max_wheel_speed: [10, 12, 10, 12], max_wheel_acceleration: 200, motor_time_constant: [0.05, 0.05, 0.04, 0.05]}
faults: [{wheel: rear_right, health: 0, onset: 2}]
controller: {allocation: wls, wls: {gamma: 1e7, twist_weight: [1, 1, 0.5], max_iterations: 50}}
