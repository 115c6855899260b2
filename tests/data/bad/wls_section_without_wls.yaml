# expect: controller.wls: wls settings given, but the allocation is not wls (got allocation cgi
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {allocation: cgi, wls: {gamma: 1e7}}
