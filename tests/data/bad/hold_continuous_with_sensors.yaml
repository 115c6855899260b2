# expect: controller.hold: continuous evaluation needs a fixed linear allocation per phase, but the sensors sample the wheels at every step
trajectory: {type: circle, radius: 2.0, speed: 0.2}
sensors: {encoders: {noise: 0.01}}
controller: {hold: continuous}
simulation: {duration: 10, dt: 0.01, integrator: rk4, seed: 1}
