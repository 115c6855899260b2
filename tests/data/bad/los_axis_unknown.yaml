# expect: controller.los_axis: unknown value (got 'sideways'; expected body_x | forward)
trajectory: {type: setpoint, target: [1, 1, 0]}
simulation: {duration: 10, dt: 0.01}
controller: {los_axis: sideways}
