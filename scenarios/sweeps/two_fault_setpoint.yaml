# Two failed wheels, set-point (docs/two-fault-control.md): every configuration x every failed pair x
# {line of sight (guidance auto), unicycle} = 48 cases. Table 3's platform and start, a target 3 m away, 30 s.
# scripts/two-fault.sh runs it and writes results/two_fault/.
name: two_fault_setpoint
base: ../examples/setpoint_two_faults_unicycle.yaml
grid:
  robot.configuration: [1, 2, 3, 4]
  faults: {wheels: [double], health: [0.0], onset: [0.0]}
  controller.guidance: [auto, unicycle]
