# expect: plant_motor_unstable.yaml:4:29: plant.motor.kp: the velocity loop is unstable on a wheel that slips
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant:
  motor: {period: 0.01, kp: 0.5}
  type: dynamic
simulation: {duration: 10, dt: 0.01}
