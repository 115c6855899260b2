# expect: plant_unknown_key.yaml:3:24: plant.mu: unknown key
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic, mu: 0.7}
simulation: {duration: 10, dt: 0.01}
