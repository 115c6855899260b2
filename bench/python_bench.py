"""The Python module's speed (docs/python.md, "Speed"): ftcsim.run against the CLI binary on one 1e6-step
scenario, and the step rate with a Python allocator in the loop. One run, medians of 7 interleaved repetitions.
Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py build/ftcsim"""
import statistics
import subprocess
import sys
import time

import numpy as np

import ftcsim

BIN = sys.argv[1]
SCENARIO = "scenarios/examples/circle_one_fault_limits.yaml"  # wls under 10 rad/s limits: the general loop
SETS = {"simulation.duration": 1000}                          # 1e6 steps of 1 ms
REPS = 7


def timed(fn):
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def median_pair(a, b):
    ta, tb = [], []
    for _ in range(REPS):
        ta.append(timed(a))
        tb.append(timed(b))
    return statistics.median(ta), statistics.median(tb)


cli_args = [BIN, "run", SCENARIO, "-q"] + [f"--set={k}={v}" for k, v in SETS.items()]
cli = lambda: subprocess.run(cli_args, check=True)
py = lambda: ftcsim.run(ftcsim.load(SCENARIO, set=SETS))  # load included, as the CLI reads its file
t_cli, t_py = median_pair(cli, py)
steps = ftcsim.load(SCENARIO, set=SETS).steps
print(f"1e6-step run ({SCENARIO}, {steps} steps): CLI process {t_cli:.3f} s, ftcsim.run {t_py:.3f} s: "
      f"ftcsim.run / CLI {t_py / t_cli:.3f} (target <= 1.05)")

short = ftcsim.load(SCENARIO, set={"simulation.duration": 100})  # 1e5 steps
A = {}


def cached_pinv(inp):
    """eq. (11) in numpy, (B Hhat)^+ computed once per known health: the cheapest useful Python allocator."""
    key = inp.Hhat.tobytes()
    if key not in A:
        A[key] = np.linalg.pinv(inp.BH)
    return A[key] @ inp.xi_c


builtin = lambda: ftcsim.run(short)
for name, fn in [("inp.builtin() (the built-in wls through the plug-in path)", lambda inp: inp.builtin()),
                 ("a numpy pinv cached per health, A @ xi_c", cached_pinv),
                 ("a constant [0, 0, 0, 0]", lambda inp: (0.0, 0.0, 0.0, 0.0))]:
    t_b, t_p = median_pair(builtin, lambda: ftcsim.run(short, allocator=fn))
    print(f"Python allocator, {name}: {short.steps / t_p / 1e6:.2f} M steps/s (target >= 0.5); built-in "
          f"{short.steps / t_b / 1e6:.2f} M steps/s")

# The batched step: 1,024 lanes of Table 1's model (the circle, weighted_pinv, a complete fault at 20 s), one
# sample per call with the wheel speeds given, every observation returned as new arrays; against one lane per
# call (Simulator(s), the single-case form), and the scalar fast path's rate (ftcsim.run of the same scenario).
TABLE1 = "scenarios/examples/circle_one_fault_weighted.yaml"
table1 = ftcsim.load(TABLE1)
LANES, CALLS = 1024, 500
batch = ftcsim.Simulator(table1, batch=LANES)
q = np.full((LANES, 4), 3.0) + 0.001 * np.arange(4 * LANES).reshape(LANES, 4) % 0.097


def batched():
    batch.reset()
    for _ in range(CALLS):
        batch.step(q)


one = ftcsim.Simulator(table1)
q1 = q[0].copy()


def single():
    one.reset()
    for _ in range(20000):
        one.step(q1)


t_batch, t_one = median_pair(batched, single)
t_run = statistics.median(timed(lambda: ftcsim.run(table1)) for _ in range(REPS))
print(f"Simulator, batch of {LANES} lanes ({TABLE1}), {CALLS} calls: {LANES * CALLS / t_batch / 1e6:.2f} M case-steps/s "
      f"(target >= 10); one case per call: {20000 / t_one / 1e6:.3f} M steps/s; ftcsim.run of the same scenario "
      f"(the fast path): {table1.steps / t_run / 1e6:.2f} M steps/s")
