# expect: faults.0.period: the fault's on or off time is shorter than one step, so the sampling cannot show it (got period 0.01 s with duty 0.5: on 0.005 s, off 0.005 s, dt 0.01 s
# Sampled at dt = period, the fault was on at every sample: a permanent fault in disguise.
trajectory: {type: circle, radius: 1.0, speed: 0.2}
faults: [{wheel: front_left, type: intermittent, health: 0, onset: 1, period: 0.01, duty: 0.5}]
simulation: {duration: 5, dt: 0.01}
