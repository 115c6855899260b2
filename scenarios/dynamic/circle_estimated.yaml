# Detection in a world that slips (results/dynamic/detection*, docs/fdi.md "On the dynamic plant"): the Table 1
# circle of circle.yaml on the dynamic plant, with the health estimated from what a real base measures: 4096-tick
# encoders read at 1 kHz and the motor drivers' currents. The wheels are 2 % larger than the controller's model
# assumes. column_removal drops a wheel once it is known dead (the right allocation for a free-rolling wheel).
name: dynamic_circle_estimated
robot:
  wheel_radius: 0.05        # a [m], the controller's model
  half_length: 0.25         # L [m]
  half_width: 0.10          # d [m]
  configuration: 4
  max_wheel_speed: 30.0     # omega_max [rad/s]: the command limit, below the motor's 32.7 rad/s free speed
plant:
  type: dynamic
  mass: 15.0                # m [kg]
  yaw_inertia: 0.36         # I_z [kg m^2]: a uniform 0.5 m x 0.2 m plate, m (l^2 + w^2) / 12
  wheel_radius: 0.051       # the wheels' true a [m]: a 2 % mismatch
sensors:
  encoders: {noise: 0.05, ticks_per_revolution: 4096}   # sigma_enc [rad/s]; one tick is 1.53 rad/s at 1 kHz
  current: {noise: 0.01}    # sigma_tau of the motor currents, as torque at the wheel [N m]
faults:
  - {wheel: rear_left, type: free_rolling, onset: 20.0}   # onset [s]; the sweeps replace it
controller:
  allocation: column_removal
  gain: 2.0                 # Kp [1/s]
  health: estimated
trajectory:
  type: circle
  center: [0, 0]
  radius: 2.0690142601946393   # [m] = 13 / (2 pi)
  speed: 0.2                # [m/s]
  heading: fixed
simulation:
  dt: 0.001                 # [s]
  duration: 21.5            # [s]
  seed: 1                   # every random stream derives from it
