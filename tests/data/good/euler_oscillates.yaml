# warn: controller.gain: Kp dt = 1.5 with euler: the Euler error factor 1 - Kp dt is negative, so the error changes sign every step (at Kp dt >= 1); use dt < 0.006667 s
trajectory: {type: circle, radius: 2.0, speed: 0.2}
controller: {gain: 150}
simulation: {duration: 10, dt: 0.01}
