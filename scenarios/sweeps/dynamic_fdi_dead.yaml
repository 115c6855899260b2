# Detection of a dead wheel on the dynamic plant: free_rolling (the motor unpowered) or locked (the wheel jammed)
# on each wheel at 20 s of scenarios/dynamic/circle_estimated.yaml, where every wheel turns at >= 1.9 rad/s; the
# runs end 1.5 s after the onset. 8 faults x 100 seeds = 800 runs.
name: dynamic_fdi_dead
base: ../dynamic/circle_estimated.yaml
grid:
  faults.0:
    - {wheel: front_left, type: free_rolling, onset: 20.0}   # onset [s]
    - {wheel: front_left, type: locked, onset: 20.0}
    - {wheel: rear_left, type: free_rolling, onset: 20.0}
    - {wheel: rear_left, type: locked, onset: 20.0}
    - {wheel: rear_right, type: free_rolling, onset: 20.0}
    - {wheel: rear_right, type: locked, onset: 20.0}
    - {wheel: front_right, type: free_rolling, onset: 20.0}
    - {wheel: front_right, type: locked, onset: 20.0}
  seed: {count: 100, first: 1}
