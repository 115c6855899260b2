# The dynamic plant's fault study on the 2 m square (scenarios/dynamic/square.yaml; results/dynamic/,
# scripts/dynamic.sh): the plant's wheel radius {0.05, 0.051} m (the controller's model assumes 0.05) x
# 17 faults (none; per wheel: weak at 30 % torque told its health, the same told 0, free_rolling, locked) x 4
# allocations = 136 cases. Told 1 is pinv; column_removal of a weak wheel told 0.3 is pinv too (it removes only a
# wheel known dead).
name: dynamic_square
base: ../dynamic/square.yaml
grid:
  plant.wheel_radius: [0.05, 0.051]   # [m]
  faults.0:
    - {wheel: front_left, health: 1.0, onset: 10.0}    # no fault (health 1)
    - {wheel: front_left, health: 0.3, onset: 10.0}
    - {wheel: front_left, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: front_left, type: free_rolling, onset: 10.0}
    - {wheel: front_left, type: locked, onset: 10.0}
    - {wheel: rear_left, health: 0.3, onset: 10.0}
    - {wheel: rear_left, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: rear_left, type: free_rolling, onset: 10.0}
    - {wheel: rear_left, type: locked, onset: 10.0}
    - {wheel: rear_right, health: 0.3, onset: 10.0}
    - {wheel: rear_right, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: rear_right, type: free_rolling, onset: 10.0}
    - {wheel: rear_right, type: locked, onset: 10.0}
    - {wheel: front_right, health: 0.3, onset: 10.0}
    - {wheel: front_right, health: 0.3, onset: 10.0, known_health: 0.0}
    - {wheel: front_right, type: free_rolling, onset: 10.0}
    - {wheel: front_right, type: locked, onset: 10.0}
  controller:
    - {allocation: pinv, gain: 2.0}
    - {allocation: weighted_pinv, gain: 2.0}
    - {allocation: wls, gain: 2.0}
    - {allocation: column_removal, gain: 2.0}
