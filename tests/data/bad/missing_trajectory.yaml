# expect: trajectory: missing required section
simulation: {duration: 10, dt: 0.01}
