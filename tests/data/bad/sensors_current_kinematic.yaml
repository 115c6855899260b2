# expect: sensors_current_kinematic.yaml:3:20: sensors.current: a sensor of the dynamic plant's motors, but the plant is kinematic
trajectory: {type: circle, radius: 2.0, speed: 0.2}
sensors: {current: {noise: 0.01}}
simulation: {duration: 10, dt: 0.01}
