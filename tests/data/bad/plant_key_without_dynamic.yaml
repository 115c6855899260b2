# expect: plant_key_without_dynamic.yaml:3:15: plant.mass: a key of the dynamic plant, but the plant is kinematic
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {mass: 12.0}
simulation: {duration: 10, dt: 0.01}
