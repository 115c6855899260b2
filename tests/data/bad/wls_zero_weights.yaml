# expect: controller.wls.twist_weight: all twist weights are zero
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {allocation: wls, wls: {twist_weight: [0, 0, 0]}}
