# expect: controller.wls.max_iterations: out of range (got 0; expected an integer 1 .. 10000)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {allocation: wls, wls: {max_iterations: 0}}
