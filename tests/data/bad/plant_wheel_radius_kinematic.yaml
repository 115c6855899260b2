# expect: plant_wheel_radius_kinematic.yaml:3:23: plant.wheel_radius: a key of the dynamic plant, but the plant is kinematic
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {wheel_radius: 0.051}
simulation: {duration: 10, dt: 0.01}
