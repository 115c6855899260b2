# The kinematic answer to scenarios/sweeps/dynamic_square.yaml: the same base with the kinematic plant, where a
# weak wheel turns at 30 % of its command and a locked one is a dead wheel (health 0); free_rolling has no
# kinematic counterpart. 13 faults x 4 allocations = 52 cases.
name: dynamic_square_kinematic
base: ../dynamic/square.yaml
grid:
  plant: [{type: kinematic}]
  faults.0:
    - {wheel: front_left, health: 1.0, onset: 10.0}    # no fault (health 1)
    - {wheel: front_left, health: 0.3, onset: 10.0}
    - {wheel: front_left, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: front_left, type: locked, onset: 10.0}
    - {wheel: rear_left, health: 0.3, onset: 10.0}
    - {wheel: rear_left, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: rear_left, type: locked, onset: 10.0}
    - {wheel: rear_right, health: 0.3, onset: 10.0}
    - {wheel: rear_right, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: rear_right, type: locked, onset: 10.0}
    - {wheel: front_right, health: 0.3, onset: 10.0}
    - {wheel: front_right, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: front_right, type: locked, onset: 10.0}
  controller:
    - {allocation: pinv, gain: 2.0}
    - {allocation: weighted_pinv, gain: 2.0}
    - {allocation: wls, gain: 2.0}
    - {allocation: column_removal, gain: 2.0}
