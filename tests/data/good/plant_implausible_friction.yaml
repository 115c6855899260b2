# warn: plant.friction: 30 is implausible for a mecanum robot (expected 0.05 .. 2)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
plant: {type: dynamic, friction: 30}
simulation: {duration: 2, dt: 0.01}
