# warn: controller.fdi.window: the dynamic plant's detector reads the motor currents at every sample
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic}
sensors: {encoders: {noise: 0.05}}
controller: {allocation: weighted_pinv, health: estimated, fdi: {window: 0.02}}
simulation: {duration: 1, dt: 0.001, seed: 3}
