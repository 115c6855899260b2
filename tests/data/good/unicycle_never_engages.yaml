# warn: controller.guidance: unicycle never engages: the known health never leaves two working wheels
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
faults: [{wheel: 2, onset: 5}]
controller: {guidance: unicycle}
