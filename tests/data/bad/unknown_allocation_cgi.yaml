# expect: controller.allocation: unknown value; did you mean 'cgi'? (got 'cig'; expected pinv | weighted_pinv | cgi | wls | direct | column_removal)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
controller: {allocation: cig}
