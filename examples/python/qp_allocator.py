"""A custom allocation law in Python, plugged into ftcsim's loop: the box-constrained least squares
    min ||B Hhat qdot - xi_c||^2 + eps ||qdot||^2   subject to  |qdot_i| <= qdot_max_i
solved by scipy at every step, against the built-in wls (Haerkegaard's active set) on the same scenario.
Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/qp_allocator.py [--quick]"""
import sys

import numpy as np
from scipy.optimize import lsq_linear  # Debian python3-scipy

import ftcsim

EPS = 1e-6  # a small weight on the speeds: a unique answer when B Hhat has a null space (4 wheels, 3 DOF)


def qp_allocator(inp):
    bound = np.where(np.isfinite(inp.qdot_max), inp.qdot_max, 1e9)
    A = np.vstack([inp.BH, np.sqrt(EPS) * np.eye(4)])
    b = np.concatenate([inp.xi_c, np.zeros(4)])
    lo, hi = -bound, np.where(bound == 0, 1e-300, bound)  # a wheel known dead: [0, 0] (lsq_linear wants lo < hi)
    return lsq_linear(A, b, bounds=(lo, hi), method="bvls").x


scenario = ftcsim.load("scenarios/examples/circle_one_fault_limits.yaml",  # 10 rad/s, front-left dead at 20 s
                       set={"simulation.duration": 30 if "--quick" in sys.argv else 65, "simulation.dt": 0.01})
builtin = ftcsim.run(scenario)
mine = ftcsim.run(scenario, allocator=qp_allocator)
for name, r in [("wls (built-in)", builtin), ("box least squares (Python)", mine)]:
    m = r.metrics["rms"]
    print(f"{name:28s} rms pos {m['pos']:.5f} m, rms psi {m['psi']:.5f} rad, rms pose {m['pose']:.5f} m")
