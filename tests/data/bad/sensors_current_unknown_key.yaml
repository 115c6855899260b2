# expect: sensors_current_unknown_key.yaml:4:21: sensors.current.sigma: unknown key
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic}
sensors: {current: {sigma: 0.01}}
simulation: {duration: 10, dt: 0.001, seed: 1}
