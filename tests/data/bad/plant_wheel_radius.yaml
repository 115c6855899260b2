# expect: plant_wheel_radius.yaml:3:38: plant.wheel_radius: must be positive (got 0
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic, wheel_radius: 0}
simulation: {duration: 10, dt: 0.01}
