# warn: controller.gain: Kp dt = 2.8 with rk4: the integrator is unstable for the error dynamics e' = -Kp e (at Kp dt >= 2.785); use dt < 0.009946 s
trajectory: {type: setpoint, target: [0.1, 0, 0]}
controller: {gain: 280}
simulation: {duration: 0.5, dt: 0.01, integrator: rk4}
