# Detection of a torque-weak motor on the dynamic plant: the rear-left motor delivers lambda of its torque from 20 s
# of scenarios/dynamic/circle_estimated.yaml, lambda from 1 (no fault) to 0.06 (just above the detector's dead
# level, 0.05), under three loads: the 15 kg base empty, with 45 kg and with 105 kg of payload (I_z grows with the
# mass, as for a uniform plate). The runs end 5 s after the onset. 10 x 3 x 100 seeds = 3000 runs.
name: dynamic_fdi_weak
base: ../dynamic/circle_estimated.yaml
grid:
  faults.0:
    - {wheel: rear_left, health: 1.0, onset: 20.0}   # no fault; onset [s]
    - {wheel: rear_left, health: 0.9, onset: 20.0}
    - {wheel: rear_left, health: 0.7, onset: 20.0}
    - {wheel: rear_left, health: 0.5, onset: 20.0}
    - {wheel: rear_left, health: 0.3, onset: 20.0}
    - {wheel: rear_left, health: 0.2, onset: 20.0}
    - {wheel: rear_left, health: 0.15, onset: 20.0}
    - {wheel: rear_left, health: 0.1, onset: 20.0}
    - {wheel: rear_left, health: 0.07, onset: 20.0}
    - {wheel: rear_left, health: 0.06, onset: 20.0}
  plant:
    - {type: dynamic, mass: 15.0, yaw_inertia: 0.36, wheel_radius: 0.051}   # m [kg], I_z [kg m^2], a [m]
    - {type: dynamic, mass: 60.0, yaw_inertia: 1.44, wheel_radius: 0.051}
    - {type: dynamic, mass: 120.0, yaw_inertia: 2.88, wheel_radius: 0.051}
  simulation.duration: [25.0]   # [s]
  seed: {count: 100, first: 1}
