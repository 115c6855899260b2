# expect: plant_rk4.yaml:4:50: simulation.integrator: the dynamic plant has its own integrator
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic}
simulation: {duration: 10, dt: 0.01, integrator: rk4}
