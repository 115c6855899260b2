#!/usr/bin/env bash
# Regenerates results/dynamic/mujoco.csv and mujoco.md (docs/dynamics.md, "Against MuJoCo"): ftcsim's dynamic
# plant against a roller-level MuJoCo model of the same base, on the manoeuvres of tests/reference. Installs
# Debian's libmujoco-dev (MuJoCo 2.2.2) if it is missing and compiles bench/mujoco/mecanum_drive.cpp against it.
# A comparison, not a test: nothing fails on the size of the differences. Not part of the main job.
# Usage: scripts/mujoco-compare.sh [OUT_DIR]   (default results/dynamic)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/dynamic}
bin=${FTCSIM:-build/ftcsim}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
missing=()
for p in libmujoco-dev python3-numpy; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
g++ -O2 -std=c++17 bench/mujoco/mecanum_drive.cpp -o "$work/mecanum_drive" -lmujoco
/usr/bin/python3 bench/mujoco/compare.py "$bin" "$work/mecanum_drive" "$out"
