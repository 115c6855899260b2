# expect: plant_motor_time_constant.yaml:2:30: robot.motor_time_constant: has no meaning with the dynamic plant
robot: {motor_time_constant: 0.05}
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic}
simulation: {duration: 10, dt: 0.01}
