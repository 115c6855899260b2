"""The position error of the paper's one-fault circle with pinv and weighted_pinv, from run(...).timeseries.
Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/plot_error.py [OUT.png]"""
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # Debian python3-matplotlib

import ftcsim

out = sys.argv[1] if len(sys.argv) > 1 else "error.png"
fig, ax = plt.subplots(figsize=(9, 3.5))
for method in ("pinv", "weighted_pinv"):
    r = ftcsim.run(ftcsim.load("scenarios/examples/circle_one_fault_weighted.yaml",
                               set={"controller.allocation": method}), timeseries=True, every=10)
    ts = r.timeseries
    ax.plot(ts["t_s"], ts["e_pos_m"], label=f"{method} (rms {r.metrics['rms']['pos']:.4f} m)")
ax.axvline(20.0, color="grey", linestyle="-.", label="t = 20 s: front_left 0")
ax.set_xlabel("t [s]")
ax.set_ylabel("position error |e_xy| [m]")
ax.legend(loc="center left", bbox_to_anchor=(1, 0.5))
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"wrote {out}")
