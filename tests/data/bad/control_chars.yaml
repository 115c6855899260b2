# expect: name: wrong type (got a list of 1; expected a string)
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
name: ["bell\a"]
