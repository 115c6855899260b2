# expect: plant_friction_negative.yaml:3:34: plant.friction: must be positive (got -0.5; expected a number > 0)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic, friction: -0.5}
simulation: {duration: 10, dt: 0.01}
