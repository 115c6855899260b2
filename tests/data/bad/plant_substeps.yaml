# expect: plant_substeps.yaml:3:34: plant.substeps: out of range (got 0; expected an integer 1 .. 1000)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic, substeps: 0}
simulation: {duration: 10, dt: 0.01}
