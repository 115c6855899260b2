# expect: plant_motor_period.yaml:3:56: plant.motor.period: the control step must be a whole number of motor periods (got 0.003 s with dt 0.01 s
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic, motor: {kp: 0.1, ki: 1, period: 0.003}}
simulation: {duration: 10, dt: 0.01}
