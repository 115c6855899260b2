# Two failed wheels, circle tracking (docs/two-fault-control.md): the Table 4 base (13 m circle at 0.2 m/s,
# faults at 20 s) x every configuration x every failed pair x {line of sight (guidance auto), unicycle} = 48
# cases. scripts/two-fault.sh runs it and writes results/two_fault/.
name: two_fault_circle
base: ../paper/table4_base.yaml
grid:
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [20.0]}   # onset [s]
  controller.guidance: [auto, unicycle]
