# expect: estimated_without_sensors.yaml:3:49: controller.health: estimated health needs wheel encoders with noise or ticks (got no sensors section
trajectory: {type: circle, radius: 2.0, speed: 0.2}
controller: {allocation: weighted_pinv, health: estimated}
simulation: {duration: 10, dt: 0.01}
