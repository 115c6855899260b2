# Two failed wheels on small circles (docs/two-fault-control.md, "The alignment phase"): the Table 4 base on
# circles of radius 1-3 m at 0.1-0.3 m/s, each centred at (2.069 m - r, 0) so that the start is 0.09 m outside
# and 0.12 m behind the circle's start, as in the base; x every configuration x every failed pair x {line of
# sight (guidance auto), unicycle} = 576 cases. scripts/two-fault.sh runs it and writes
# results/two_fault/small_circles.csv; it fails unless unicycle's whole-run RMS is below LOS's in every case.
name: two_fault_small_circles
base: ../paper/table4_base.yaml
grid:
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [20.0]}   # onset [s]
  trajectory:   # radius [m], speed [m/s]; center [m] = (2.0690142601946393 - radius, 0)
    - {type: circle, center: [1.0690142601946393, 0], radius: 1.0, speed: 0.1, heading: fixed}
    - {type: circle, center: [1.0690142601946393, 0], radius: 1.0, speed: 0.2, heading: fixed}
    - {type: circle, center: [1.0690142601946393, 0], radius: 1.0, speed: 0.3, heading: fixed}
    - {type: circle, center: [0.5690142601946393, 0], radius: 1.5, speed: 0.1, heading: fixed}
    - {type: circle, center: [0.5690142601946393, 0], radius: 1.5, speed: 0.2, heading: fixed}
    - {type: circle, center: [0.5690142601946393, 0], radius: 1.5, speed: 0.3, heading: fixed}
    - {type: circle, center: [0.0690142601946393, 0], radius: 2.0, speed: 0.1, heading: fixed}
    - {type: circle, center: [0.0690142601946393, 0], radius: 2.0, speed: 0.2, heading: fixed}
    - {type: circle, center: [0.0690142601946393, 0], radius: 2.0, speed: 0.3, heading: fixed}
    - {type: circle, center: [-0.9309857398053607, 0], radius: 3.0, speed: 0.1, heading: fixed}
    - {type: circle, center: [-0.9309857398053607, 0], radius: 3.0, speed: 0.2, heading: fixed}
    - {type: circle, center: [-0.9309857398053607, 0], radius: 3.0, speed: 0.3, heading: fixed}
  controller.guidance: [auto, unicycle]
