# expect: controller.desaturation: unknown value; did you mean 'scale'? (got 'scael'; expected none | scale)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {desaturation: scael}
