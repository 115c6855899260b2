#!/usr/bin/env bash
# Prints every performance figure of docs/performance.md in one run. Release build, this machine.
# Usage: scripts/bench.sh [REPORT_FILE]   (the report is also printed; default bench/last-run.txt, not committed)
set -euo pipefail
cd "$(dirname "$0")/.."
report=${1:-bench/last-run.txt}
need=()
command -v hyperfine >/dev/null || need+=(hyperfine)
[[ -x /usr/bin/time ]] || need+=(time)
if ((${#need[@]})); then
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi
scripts/install-deps.sh --bench
scripts/build.sh -DFTCSIM_BUILD_BENCH=ON >/dev/null
bin=build/ftcsim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
exec > >(tee "$report")

echo "# ftcsim benchmarks, $(date -u +%Y-%m-%dT%H:%MZ), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(free -g | awk '/Mem:/{print $2}') GiB"
echo
echo "## Step loop (Google Benchmark, 1e6 steps, one core, median of 9)"
build/bench/ftcsim_bench --benchmark_repetitions=9 --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$tmp/gb.json" 2>/dev/null
python3 - "$tmp/gb.json" "$tmp/rate" <<'PY'
import json, sys
b = {r["run_name"]: r for r in json.load(open(sys.argv[1]))["benchmarks"] if r.get("aggregate_name") == "median"}
rate = {k.split("/")[0]: v["steps_per_s"] for k, v in b.items() if "steps_per_s" in v}
f, h, r, n = (rate[k] for k in ("BM_ftcsim_euler", "BM_handwritten_euler", "BM_ftcsim_rk4", "BM_naive_pinv_every_step"))
print(f"ftcsim Euler:                    {f / 1e6:7.2f} M steps/s")
open(sys.argv[2], "w").write(f"{f}\n")
print(f"hand-written Eigen loop:         {h / 1e6:7.2f} M steps/s")
print(f"ratio ftcsim / hand-written:     {f / h:7.3f}   (target >= 0.8)")
print(f"ftcsim RK4:                      {r / 1e6:7.2f} M steps/s; RK4 / Euler cost per step {f / r:.2f}x (target <= 4.5)")
print(f"naive (pinv every step):         {n / 1e6:7.2f} M steps/s; ftcsim is {f / n:.1f}x faster")
print()
print("## Allocation under 10 rad/s wheel limits (the sampled loop, same setup, median of 9)")
lim = {k[len("BM_limited_"):]: v for k, v in rate.items() if k.startswith("BM_limited_")}
wp = lim["weighted_pinv"]
print(f"weighted_pinv, plant clips:      {wp / 1e6:7.2f} M steps/s ({f / wp:.2f}x the fast path's cost per step)")
for m, target in (("scale", 1.3), ("cgi", None), ("wls", 5.0), ("direct", None)):
    extra = ""
    if m == "wls":
        it = b["BM_limited_wls/real_time"]["wls_iterations_per_step"]
        extra = f"; {it:.4f} active-set iterations per step"
    t = f" (target <= {target})" if target else ""
    print(f"{m + ':':32} {lim[m] / 1e6:7.2f} M steps/s; cost per step {wp / lim[m]:.2f}x weighted_pinv under the same "
          f"limits{t}, {f / lim[m]:.2f}x the unlimited fast path{extra}")
print()
print("## Two failed wheels (same setup, wheels failing at 20 s, median of 9)")
los = rate["BM_two_fault_los"]
print(f"LOS (guidance auto, fast path):  {los / 1e6:7.2f} M steps/s")
for k, label in (("BM_two_fault_unicycle_centre", "unicycle, centre look-ahead:"),
                 ("BM_two_fault_unicycle_kanayama", "unicycle, Kanayama:")):
    print(f"{label:32} {rate[k] / 1e6:7.2f} M steps/s; cost per step {los / rate[k]:.2f}x LOS's")
print()
print("## Active fault tolerance (same setup, wheel 1 failing at 20 s, median of 9)")
ts, est = rate["BM_health_true_sensors"], rate["BM_health_estimated"]
print(f"fast path (health true, no sensors): {f / 1e6:7.2f} M steps/s")
print(f"health true, noisy encoders:     {ts / 1e6:7.2f} M steps/s; cost per step {f / ts:.2f}x the fast path")
print(f"health estimated (CUSUM + RLS):  {est / 1e6:7.2f} M steps/s; cost per step {f / est:.2f}x the fast path, "
      f"{ts / est:.2f}x with the encoders alone")
estp = rate["BM_health_estimated_pose"]
print(f"the same with the pose sensor:   {estp / 1e6:7.2f} M steps/s; cost per step {est / estp:.2f}x without it")
print()
print("## The dynamic plant (Table 1's circle at dt = 1 ms, free-rolling wheel 1 from 20 s, median of 9)")
dyn = rate["BM_dynamic_plant"]
it = b["BM_dynamic_plant/real_time"]["newton_iterations_per_step"]
print(f"dynamic plant:                   {dyn / 1e6:7.2f} M steps/s (target >= 3); cost per step {f / dyn:.1f}x the "
      f"kinematic fast path; {it:.3f} Newton iterations per step")
print()
print("## Step by step (core/stepper.hpp: lanes of Table 1's model, the caller's wheel speeds, observations written; median of 9)")
for lanes in (1024, 64):
    s = b[f"BM_stepper_lanes/{lanes}/real_time"]["case_steps_per_s"]
    print(f"{lanes:4d} lanes:                      {s / 1e6:7.2f} M case-steps/s; cost per case-step {f / s:.2f}x the fast path")
print()
isa = b["BM_batch_table1/0/real_time"].get("label", "?")
print(f"## Batched simulation (core/batch.hpp: 16 cases of Table 1's model in packs of 4 lanes, {isa}; median of 9)")
for arg, label in ((1, "libm sin/cos (exact, default):"), (0, "polynomial sin/cos (fast):")):
    s = b[f"BM_batch_table1/{arg}/real_time"]["case_steps_per_s"]
    print(f"{label:32} {s / 1e6:7.2f} M case-steps/s; {s / h:.2f}x the hand-written loop (target >= 3), {s / f:.2f}x the fast path")
for arg, label, base in ((1, "10 rad/s limits, exact:", "weighted_pinv"), (0, "10 rad/s limits, fast:", "weighted_pinv"),
                         (3, "limits + scale, exact:", "scale"), (2, "limits + scale, fast:", "scale")):
    s = b[f"BM_batch_limited/{arg}/real_time"]["case_steps_per_s"]
    print(f"{label:32} {s / 1e6:7.2f} M case-steps/s; {s / lim[base]:.2f}x the same cases one at a time ({lim[base] / 1e6:.2f} M steps/s)")
for arg, label, one in ((0, "health true, noisy encoders:", ts), (1, "health estimated (CUSUM + RLS):", est),
                        (2, "estimated, with the pose sensor:", estp)):
    s = b[f"BM_batch_health/{arg}/real_time"]["case_steps_per_s"]
    print(f"{label:32} {s / 1e6:7.2f} M case-steps/s; {s / one:.2f}x the same model one at a time ({one / 1e6:.2f} M steps/s)")
PY
echo
echo "## Whole process: ftcsim run, Table 1 scenario (hyperfine, median)"
base=scenarios/paper/table12_base.yaml
hyperfine -N -w 1 -r 5 --export-json "$tmp/big.json" "$bin run $base -q --set simulation.dt=6.5e-06" >/dev/null 2>&1
hyperfine -N -w 3 -r 30 --export-json "$tmp/small.json" "$bin run $base -q --set simulation.dt=6.5 --set controller.gain=0.1" >/dev/null 2>&1
python3 - "$tmp/big.json" "$tmp/small.json" <<'PY'
import json, sys
big = json.load(open(sys.argv[1]))["results"][0]["median"]
small = json.load(open(sys.argv[2]))["results"][0]["median"]
print(f"10,000,000 steps: {big:.3f} s ({1e7 / big / 1e6:.1f} M steps/s end to end)")
print(f"10 steps (start-up, parsing, output): {small * 1e3:.2f} ms = {100 * small / big:.2f} % of the 10M-step run (target < 5 %)")
PY
echo
echo "## Memory: peak RSS, summary only"
for dt in 0.00065 6.5e-06; do
  /usr/bin/time -f "%M" -o "$tmp/rss" "$bin" run "$base" -q --set simulation.dt=$dt
  echo "$dt $(cat "$tmp/rss")" >>"$tmp/rss.txt"
done
python3 - "$tmp/rss.txt" <<'PY'
import sys
(d1, r1), (d2, r2) = [l.split() for l in open(sys.argv[1])]
print(f"1e5 steps: {int(r1)} KiB; 1e7 steps: {int(r2)} KiB; difference {abs(int(r2) - int(r1))} KiB (target < 1024)")
PY
echo
echo "## Time series: streamed rows per second (1e6 steps, difference of medians with and without --timeseries)"
hyperfine -N -w 1 -r 5 --export-json "$tmp/ts.json" \
  "$bin run $base -q --set simulation.dt=6.5e-05" \
  "$bin run $base -q --set simulation.dt=6.5e-05 --timeseries --out $tmp/ts" >/dev/null 2>&1
python3 - "$tmp/ts.json" "$tmp/ts/timeseries.csv" <<'PY'
import json, os, sys
a, b = (r["median"] for r in json.load(open(sys.argv[1]))["results"])
print(f"without {a:.3f} s, with {b:.3f} s: {1e6 / (b - a) / 1e6:.2f} M rows/s (target >= 2); file {os.path.getsize(sys.argv[2]) / 2**20:.0f} MiB")
PY
echo
echo "## Sweeps (wall time, hyperfine median)"
hyperfine -N -w 1 -r 5 --export-json "$tmp/paper.json" \
  "bash -c '$bin sweep scenarios/paper/table12.yaml -q --out $tmp/p12 && $bin sweep scenarios/paper/table3.yaml -q --out $tmp/p3 && $bin sweep scenarios/paper/table4.yaml -q --out $tmp/p4'" >/dev/null 2>&1
hyperfine -N -w 1 -r 5 --export-json "$tmp/jobs.json" \
  "$bin sweep bench/sweep_200.yaml -q --jobs 1 --out $tmp/j1" "$bin sweep bench/sweep_200.yaml -q --jobs 2 --out $tmp/j2" \
  "$bin sweep bench/sweep_200.yaml -q --jobs 1 --batch off --out $tmp/j3" "$bin sweep bench/sweep_200.yaml -q --jobs 2 --batch off --out $tmp/j4" >/dev/null 2>&1
python3 - "$tmp/paper.json" "$tmp/jobs.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))["results"][0]["median"]
j1, j2, o1, o2 = (r["median"] for r in json.load(open(sys.argv[2]))["results"])
print(f"paper's four tables (3 sweeps, 56 cases): {p:.3f} s (target < 1 s)")
print(f"200 cases x 65,000 steps, --batch off: --jobs 1 {o1:.3f} s, --jobs 2 {o2:.3f} s: {o1 / o2:.2f}x (target >= 1.8)")
print(f"the same, batched (the default): --jobs 1 {j1:.3f} s, --jobs 2 {j2:.3f} s: {j1 / j2:.2f}x; {o2 / j2:.2f}x --batch off at --jobs 2")
PY
cmp "$tmp/j1/runs.csv" "$tmp/j2/runs.csv" && cmp "$tmp/j1/runs.csv" "$tmp/j4/runs.csv" &&
  echo "--jobs 1 and --jobs 2, batched or not: outputs byte-identical"
/usr/bin/time -f "%e %M" -o "$tmp/10k" "$bin" sweep bench/sweep_10k.yaml -q --out "$tmp/s10k"
read -r wall rss <"$tmp/10k"
echo "$(($(wc -l <"$tmp/s10k/runs.csv") - 1))-case sweep (6,500 steps each, all cores): ${wall} s wall, peak RSS $((rss / 1024)) MiB"
echo
echo "## Sweep preparation and the lazy grid"
# The ideal: the sweep's own cases, prepared and run one at a time in one process without the sweep machinery
# (bench/bench_sweep.cpp, median of 3 passes), spread over 2 cores; measured next to the real sweep.
build/bench/ftcsim_bench_sweep bench/sweep_10k.yaml 3 >"$tmp/cases.json"
hyperfine -N -w 1 -r 5 --export-json "$tmp/dry.json" "$bin sweep bench/sweep_10k.yaml --dry-run" >/dev/null 2>&1
# The sweep's start: the process alone, and the whole process for a one-case shard (load, plan, one case, publish).
hyperfine -N -w 2 -r 15 --export-json "$tmp/start.json" "$bin --version" \
  "$bin sweep bench/sweep_10k.yaml -q --shard 1/12928 --out $tmp/shard1" >/dev/null 2>&1
# The three modes, and the same cases with one step each (their faults never act: what the sweep costs beyond the
# stepping), alternated over 7 rounds so that the machine's drift slows them alike (scripts/common/interleaved.py).
python3 scripts/common/interleaved.py "$tmp/j10k.json" 7 "$bin sweep bench/sweep_10k.yaml -q --jobs 2 --out $tmp/s10k2" \
  "$bin sweep bench/sweep_10k.yaml -q --jobs 2 --batch off --out $tmp/s10k3" \
  "$bin sweep bench/sweep_10k.yaml -q --jobs 2 --batch fast --out $tmp/s10k4" \
  "$bin sweep bench/sweep_10k.yaml -q --jobs 2 --set simulation.duration=0.01 --out $tmp/s10k5"
cmp "$tmp/s10k2/runs.csv" "$tmp/s10k3/runs.csv" && echo "12,928-case sweep: --batch exact (default) and --batch off runs.csv byte-identical"
for m in exact off fast; do /usr/bin/time -f "%M" -o "$tmp/rss_$m" "$bin" sweep bench/sweep_10k.yaml -q --jobs 2 --batch $m --out "$tmp/rss_dir_$m"; done
build/bench/ftcsim_bench_sweep bench/sweep_10k.yaml 3 >"$tmp/cases2.json"
/usr/bin/time -f "%e %M" -o "$tmp/10M" "$bin" sweep bench/sweep_10M.yaml --dry-run --shard 1/10000000 >/dev/null
python3 - "$tmp/dry.json" "$tmp/j10k.json" "$tmp/rate" "$tmp/10M" "$tmp/cases.json" "$tmp/cases2.json" "$tmp" <<'PY'
import json, statistics, sys
dry = json.load(open(sys.argv[1]))["results"][0]["median"]
alternated = json.load(open(sys.argv[2]))
run_exact, run, run_fast, one_step = (r["median"] for r in alternated["results"])
per_round = {m: sorted(t[1] / t[i] for t in alternated["rounds"]) for m, i in (("exact", 0), ("fast", 2))}
fast = float(open(sys.argv[3]).read())
wall, rss = open(sys.argv[4]).read().split()
before, after = (json.load(open(p)) for p in sys.argv[5:7])
cases, steps = before["cases"], before["steps"]
prep = statistics.mean([before["prepare_us_per_case"], after["prepare_us_per_case"]])
rate = statistics.mean([before["step_rate_per_s"], after["step_rate_per_s"]])
ideal = steps / (2 * rate)
print(f"case preparation ({cases} cases of bench/sweep_10k.yaml, each read and planned as the sweep does, in case order with a worker's memos, mean of two "
      f"medians of 3): {prep:.1f} us per case (target < 20); before and after the sweeps: "
      f"{before['prepare_us_per_case']:.1f}, {after['prepare_us_per_case']:.1f} us")
print(f"--dry-run of the same sweep, whole process (load, preparation, listing), median: {dry:.3f} s, "
      f"{dry / cases * 1e6:.1f} us per case")
print(f"single-run step rate of these cases: {rate / 1e6:.2f} M steps/s (before {before['step_rate_per_s'] / 1e6:.2f}, "
      f"after {after['step_rate_per_s'] / 1e6:.2f}); fast path (Table 1 setup above): {fast / 1e6:.2f}")
print(f"{cases}-case sweep, --jobs 2, --batch off (median of 7 rounds, alternated with the others): {run:.3f} s; ideal {ideal:.3f} s ({steps:.0f} steps / (2 x "
      f"{rate / 1e6:.2f} M steps/s)): {ideal / run:.2f} x the ideal (target >= 0.8); against the fast-path rate: "
      f"{steps / (2 * fast) / run:.2f} x")
brate = statistics.mean([before["batch_step_rate_per_s"], after["batch_step_rate_per_s"]])
frate = statistics.mean([before["fast_step_rate_per_s"], after["fast_step_rate_per_s"]])
rss_mode = {m: int(open(f"{sys.argv[7]}/rss_{m}").read()) / 1024 for m in ("off", "exact", "fast")}
print(f"batched ({before['isa']}), the same cases in the sweep's chunks: {brate / 1e6:.2f} M case-steps/s with libm's sin/cos, "
      f"{frate / 1e6:.2f} M with the polynomial ({brate / rate:.2f}x and {frate / rate:.2f}x alone)")
for label, t, r, m in (("--batch exact (default)", run_exact, brate, "exact"), ("--batch fast", run_fast, frate, "fast")):
    ideal_b = steps / (2 * r)
    pr = per_round[m]
    print(f"{cases}-case sweep, --jobs 2, {label}: {t:.3f} s, {run / t:.2f}x --batch off (target >= 2.5; round by round "
          f"{statistics.median(pr):.2f}x, {pr[0]:.2f}x to {pr[-1]:.2f}x); its ideal "
          f"{ideal_b:.3f} s (steps / (2 x {r / 1e6:.2f} M)): {ideal_b / t:.2f}x, with the preparation "
          f"{(ideal_b + cases * prep * 1e-6 / 2) / t:.2f}x (target >= 0.9); peak RSS {rss_mode[m]:.0f} MiB (off: {rss_mode['off']:.0f})")
ideal_b = steps / (2 * brate)
print(f"the same {cases} cases with one step each (--set simulation.duration=0.01, their faults never act), --jobs 2: "
      f"{one_step:.3f} s, {2 * one_step / cases * 1e6:.1f} us of the 2 cores' time per case: the sweep's cost beyond the "
      f"stepping. "
      f"With it, --batch exact is at most ideal / (ideal + {one_step:.3f} s) = {ideal_b / (ideal_b + one_step):.2f}x its "
      f"ideal; 0.9x would leave it {ideal_b / 9:.3f} s, {ideal_b / 9 * 2 / cases * 1e6:.1f} us per case")
floor = statistics.mean([before["digits_us_per_case"] + before["sha256_us_per_case"], after["digits_us_per_case"] + after["sha256_us_per_case"]])
print(f"of which the rows' least text (bench_sweep): their {before['figures_per_case']} run figures as digits twice "
      f"(std::to_chars, nlohmann) and the SHA-256 of the resolved scenario, {floor:.1f} us per case "
      f"({before['digits_us_per_case']:.1f} + {before['sha256_us_per_case']:.1f} us before the sweeps)")
process, shard1 = (r["median"] for r in json.load(open(f"{sys.argv[7]}/start.json"))["results"])
digits = statistics.mean([before["digits_us_per_case"], after["digits_us_per_case"]])
floor_s = shard1 + cases * (prep + digits) * 1e-6 / 2  # the preparation hashes the resolved scenario
print(f"the start: the process alone (--version) {process * 1e3:.1f} ms, a one-case shard of this sweep {shard1 * 1e3:.1f} ms. "
      f"That start, the preparation (its SHA-256 included) and the run figures' digits alone take {floor_s:.3f} s of the "
      f"2 cores' wall time; 0.9x of the ideal "
      f"allows {ideal_b / 9:.3f} s beyond the stepping; with nothing else, --batch exact would be at most "
      f"{ideal_b / (ideal_b + floor_s):.2f}x its ideal")
print(f"10,000,000-case grid, --dry-run --shard 1/10000000: {float(wall):.2f} s, peak RSS {int(rss) / 1024:.1f} MiB (target < 1 s, < 50 MiB)")
PY
# The same ideal for 10,000 dynamic-plant cases (bench/sweep_dynamic_10k.yaml).
build/bench/ftcsim_bench_sweep bench/sweep_dynamic_10k.yaml 3 >"$tmp/dcases.json"
hyperfine -N -w 1 -r 5 --export-json "$tmp/dj.json" "$bin sweep bench/sweep_dynamic_10k.yaml -q --jobs 2 --out $tmp/sd10k" >/dev/null 2>&1
build/bench/ftcsim_bench_sweep bench/sweep_dynamic_10k.yaml 3 >"$tmp/dcases2.json"
python3 - "$tmp/dj.json" "$tmp/dcases.json" "$tmp/dcases2.json" <<'PY'
import json, statistics, sys
run = json.load(open(sys.argv[1]))["results"][0]["median"]
before, after = (json.load(open(p)) for p in sys.argv[2:4])
cases, steps = before["cases"], before["steps"]
rate = statistics.mean([before["step_rate_per_s"], after["step_rate_per_s"]])
ideal = steps / (2 * rate)
print(f"{cases}-case dynamic sweep (bench/sweep_dynamic_10k.yaml), --jobs 2 (median of 5): {run:.3f} s; single-run rate "
      f"{rate / 1e6:.2f} M steps/s (before {before['step_rate_per_s'] / 1e6:.2f}, after {after['step_rate_per_s'] / 1e6:.2f}); "
      f"ideal {ideal:.3f} s: {ideal / run:.2f} x the ideal (target >= 0.8)")
PY
/usr/bin/time -f "%e %M" -o "$tmp/1M" "$bin" sweep bench/sweep_1M.yaml -q --jobs 2 --out "$tmp/s1M"
read -r wall rss <"$tmp/1M"
echo "1,000,000-case sweep of 100-step cases (bench/sweep_1M.yaml, --jobs 2): ${wall} s, peak RSS $((rss / 1024)) MiB (target < 100 MiB)"
rm -rf "$tmp/s1M"
/usr/bin/time -f "%e %M" -o "$tmp/1Ms" "$bin" sweep bench/sweep_1M_seeded.yaml -q --jobs 2 --out "$tmp/s1Ms"
read -r wall rss <"$tmp/1Ms"
echo "1,000,000-case seeded sweep, 1,000 groups x 1,000 seeds, with groups.csv (bench/sweep_1M_seeded.yaml, --jobs 2): ${wall} s, peak RSS $((rss / 1024)) MiB (target < 100 MiB)"
rm -rf "$tmp/s1Ms"
# The same Monte Carlo with the health estimated (the detector on the noisy encoders), batched and --batch off.
for m in exact off; do
  /usr/bin/time -f "%e %M" -o "$tmp/1Me_$m" "$bin" sweep bench/sweep_1M_seeded.yaml --set controller.health=estimated -q --jobs 2 \
    --batch $m --out "$tmp/s1Me_$m"
done
cmp "$tmp/s1Me_exact/runs.csv" "$tmp/s1Me_off/runs.csv" && cmp "$tmp/s1Me_exact/groups.csv" "$tmp/s1Me_off/groups.csv" &&
  echo "the estimated-health Monte Carlo: runs.csv and groups.csv byte-identical batched and --batch off"
read -r wall_e rss_e <"$tmp/1Me_exact"
read -r wall_o rss_o <"$tmp/1Me_off"
echo "1,000,000-case seeded sweep with health estimated (--set controller.health=estimated, --jobs 2, one run each):" \
  "batched ${wall_e} s, --batch off ${wall_o} s: $(python3 -c "print(f'{$wall_o / $wall_e:.2f}')")x; peak RSS" \
  "$((rss_e / 1024)) MiB and $((rss_o / 1024)) MiB"
rm -rf "$tmp/s1Me_exact" "$tmp/s1Me_off"
if [[ -d build/python/ftcsim ]]; then
  echo
  echo "## The Python module (bench/python_bench.py, medians of 7 interleaved repetitions)"
  PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py "$bin"
else
  echo "(the Python module is not built: scripts/install-deps.sh --python, then scripts/build.sh)"
fi
