#!/usr/bin/env bash
# The main job: installs what is missing, builds, and regenerates the paper's Tables 1-4 with the
# comparison against the published values (results/paper/, docs/paper-reproduction.md), and the allocation-
# under-limits tables (results/allocation_under_limits/), and the two-failed-wheel comparison of line of sight and
# the unicycle law (results/two_fault/), the fault-detection Monte Carlo (results/fdi/), and the dynamic plant's
# fault study and its detection study (results/dynamic/), and the fault-tolerance benchmark of the built-in
# allocation methods (results/benchmark/). Builds only the tool; scripts/test.sh builds the tests and
# benchmarks. Prints how long each part took.
set -euo pipefail
cd "$(dirname "$0")/.."
part() { echo "main.sh: $1: $((SECONDS - start)) s"; start=$SECONDS; }
start=$SECONDS
scripts/install-deps.sh
part "install"
scripts/build.sh --tool >/dev/null
part "build (the tool only)"
scripts/reproduce-paper.sh
echo "wrote results/paper/table1.csv .. table4.csv, tables.json, comparison.csv, comparison.md"
scripts/allocation-under-limits.sh
echo "wrote results/allocation_under_limits/runs.csv, table.csv, table.md"
scripts/two-fault.sh
echo "wrote results/two_fault/setpoint.csv, circle.csv, saturation.csv, symmetry.csv, los_axis.csv, summary.md, cases.md, figures/"
scripts/fdi.sh
echo "wrote results/fdi/detection.csv, healthy.csv, monte_carlo.csv, summary.md"
scripts/dynamic.sh
echo "wrote results/dynamic/table.csv, summary.md, runs_circle.csv, runs_square.csv, runs_circle_kinematic.csv, runs_square_kinematic.csv, detection.csv, weak.csv, detection.md"
scripts/benchmark.sh
echo "wrote results/benchmark/table.csv, scores.csv, summary.md"
part "the main job"
