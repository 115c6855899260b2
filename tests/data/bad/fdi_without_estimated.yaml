# expect: fdi_without_estimated.yaml:3:33: controller.fdi: fdi settings given, but the health is not estimated (got health true
trajectory: {type: circle, radius: 2.0, speed: 0.2}
controller: {health: true, fdi: {cusum_threshold: 9}}
simulation: {duration: 10, dt: 0.01}
