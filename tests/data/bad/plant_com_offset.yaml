# expect: plant_com_offset.yaml:3:36: plant.com_offset: the centre of mass lifts a wheel off the ground (got [0.2, 0.1] m
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic, com_offset: [0.2, 0.1]}
simulation: {duration: 10, dt: 0.01}
