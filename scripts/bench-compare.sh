#!/usr/bin/env bash
# Measures the fast path of this checkout against an earlier revision, side by side in one run: builds REV's
# benchmark in a temporary git worktree, then alternates the two binaries ROUNDS times (BM_ftcsim_euler and the
# hand-written baseline, 5 repetitions each, randomly interleaved; then RK4, the sampled loop with limits and wls,
# estimated health and the unicycle law, 3 each) and prints the medians and their ratios. Also counts the
# instructions of a 1e6-step `ftcsim run` of both with callgrind, which does not depend on the machine's load.
# Usage: scripts/bench-compare.sh REV [ROUNDS]   (for example the commit before a core change; default 5 rounds)
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?usage: scripts/bench-compare.sh REV [ROUNDS]}
rounds=${2:-5}
scripts/build.sh -DFTCSIM_BUILD_BENCH=ON >/dev/null
tmp=$(mktemp -d)
trap 'git worktree remove --force "$tmp/src" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
git worktree add -q --detach "$tmp/src" "$rev"
cmake -S "$tmp/src" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release -DFTCSIM_BUILD_TESTS=OFF >/dev/null
cmake --build "$tmp/build" -j"$(nproc)" --target ftcsim ftcsim_bench >/dev/null
# RK4 and the sampled loop (limits with weighted_pinv and wls, estimated health, the unicycle law), 3 repetitions a round.
sampled='BM_(ftcsim_rk4|limited_weighted_pinv|limited_wls|health_estimated|two_fault_unicycle_kanayama)(/|$)'
for ((i = 1; i <= rounds; ++i)); do
  for side in old new; do
    bin=build/bench/ftcsim_bench
    [[ $side == old ]] && bin=$tmp/build/bench/ftcsim_bench
    "$bin" --benchmark_filter='BM_(ftcsim|handwritten)_euler' --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true \
      --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null >"$tmp/$side.$i.json"
    "$bin" --benchmark_filter="$sampled" --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true \
      --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null >"$tmp/$side.sampled.$i.json"
  done
done
base=scenarios/paper/table12_base.yaml
for side in old new; do
  bin=build/ftcsim
  [[ $side == old ]] && bin=$tmp/build/ftcsim
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.$side" "$bin" run "$base" -q --set simulation.dt=6.5e-05 \
    2>&1 | sed -n 's/.*I *refs: *//p' | tr -d , >"$tmp/ir.$side"
done
/usr/bin/python3 - "$tmp" "$rounds" "$rev" <<'PY'
import json, statistics, sys
tmp, rounds, rev = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def rates(side):
    out = {"ftcsim": [], "handwritten": []}
    for i in range(1, rounds + 1):
        for r in json.load(open(f"{tmp}/{side}.{i}.json"))["benchmarks"]:
            if r.get("aggregate_name") == "median":
                out["ftcsim" if "ftcsim" in r["run_name"] else "handwritten"].append(r["steps_per_s"])
    return out
o, n = rates("old"), rates("new")
mo, mn = statistics.median(o["ftcsim"]), statistics.median(n["ftcsim"])
per_round = [a / b for a, b in zip(n["ftcsim"], o["ftcsim"])]
print(f"fast path (Table 1 setup, Euler), {rounds} alternating rounds of 5 repetitions, medians:")
print(f"  {rev}: {mo / 1e6:.2f} M steps/s; this checkout: {mn / 1e6:.2f} M steps/s; ratio {mn / mo:.3f} "
      f"(per round {min(per_round):.3f} .. {max(per_round):.3f}; target >= 0.9)")
def hand(d):  # per round: ftcsim over the hand-written loop of the same binary, interleaved in one run
    r = [a / b for a, b in zip(d["ftcsim"], d["handwritten"])]
    return f"{statistics.median(r):.3f} ({min(r):.3f} .. {max(r):.3f})"
print(f"  against the hand-written loop, median of the per-round ratios: {rev} {hand(o)}, this checkout {hand(n)}")
def sampled(side):
    out = {}
    for i in range(1, rounds + 1):
        for r in json.load(open(f"{tmp}/{side}.sampled.{i}.json"))["benchmarks"]:
            if r.get("aggregate_name") == "median":
                out.setdefault(r["run_name"].split("/")[0], []).append(r["steps_per_s"])
    return out
so, sn = sampled("old"), sampled("new")
print(f"other loops, {rounds} alternating rounds of 3 repetitions, medians [M steps/s] (target: ratio >= 1 within noise):")
for name in so:
    a, b = statistics.median(so[name]), statistics.median(sn.get(name, [float("nan")]))
    print(f"  {name}: {rev} {a / 1e6:.2f}, this checkout {b / 1e6:.2f}, ratio {b / a:.3f}")
io, inew = (int(open(f"{tmp}/ir.{s}").read()) for s in ("old", "new"))
print(f"instructions of a 1e6-step run (callgrind): {rev} {io:,}, this checkout {inew:,}: {io / inew:.3f} of the old rate")
PY
