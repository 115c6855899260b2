# expect: uniform_out_of_order.yaml:4:33: faults.0.onset.uniform: range out of order or out of bounds (got [30, 20]; expected [a, b] with 0 <= a <= b [s])
trajectory: {type: circle, radius: 2.0, speed: 0.2}
faults:
  - {wheel: 2, onset: {uniform: [30, 20]}}
simulation: {duration: 40, dt: 0.01}
