# expect: sensors_current_noise_zero.yaml:5:28: sensors.current.noise: estimated health on the dynamic plant normalises its torque residual by the current noise
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic}
controller: {health: estimated}
sensors: {current: {noise: 0.0}}
simulation: {duration: 10, dt: 0.001, seed: 1}
