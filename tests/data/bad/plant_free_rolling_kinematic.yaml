# expect: plant_free_rolling_kinematic.yaml:3:27: faults.0.type: a free-rolling wheel needs the dynamic plant
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults: [{wheel: 2, type: free_rolling, onset: 1}]
simulation: {duration: 10, dt: 0.01}
