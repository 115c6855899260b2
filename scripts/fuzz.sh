#!/usr/bin/env bash
# Builds a libFuzzer target (clang 14, -fsanitize=fuzzer,address,undefined) and runs it for a bounded time.
# Targets: scenario (scenario files and --set, seeded from scenarios/ and tests/data/), sweep (sweep files
# and --set, seeded from the shipped sweeps with absolute base paths and inline-base sweeps), merge (shard
# directories as "#FILE DIR/NAME" sections, seeded from real shard outputs). Findings go to
# build-fuzz/findings-TARGET/; the exit code is non-zero then.
# Usage: scripts/fuzz.sh [TARGET] [SECONDS]   (default scenario, 60 s; each corpus in build-fuzz/ grows across runs)
set -euo pipefail
cd "$(dirname "$0")/.."
target=scenario
if [[ ${1:-} =~ ^(scenario|sweep|merge)$ ]]; then target=$1; shift; fi
seconds=${1:-60}
scripts/install-deps.sh
missing=()
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
out=build-fuzz
mkdir -p "$out/corpus-$target" "$out/findings-$target"
version=$(sed -n 's/^project(ftcsim VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
# The same version and commit as build/ftcsim, so that merge accepts the seed shards it wrote.
cmake -DSRC="$PWD" -DOUT="$out/version.cpp" -DVERSION="$version" -P cmake/version.cmake
bin=$out/fuzz_$target
srcs=(src/core/*.cpp src/core/allocation/*.cpp src/io/*/*.cpp "$out/version.cpp" "fuzz/fuzz_$target.cpp")
if [[ ! -x $bin ]] || [[ -n $(find src include fuzz -newer "$bin" -print -quit) ]]; then
  echo "fuzz: building $bin" >&2
  clang++-14 -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -Iinclude -I/usr/include/eigen3 "${srcs[@]}" -lyaml-cpp -lfmt -lcrypto -lpthread -o "$bin"
fi
seeds=$(mktemp -d)
trap 'rm -rf "$seeds"' EXIT
case $target in
  scenario)
    # A relative "file:" is made absolute so that each seed still reads its CSV reference.
    n=0
    while IFS= read -r f; do
      n=$((n + 1))
      sed "s|\(file: *\)\([^/ ,}][^ ,}]*\.csv\)|\1$PWD/$(dirname "$f")/\2|" "$f" >"$seeds/$n-$(basename "$f")"
    done < <(find scenarios tests/data -name '*.yaml')
    ;;
  sweep)
    for f in scenarios/sweeps/*.yaml scenarios/paper/*.yaml bench/sweep_200.yaml; do
      grep -q '^grid:' "$f" || continue
      sed "s|^base: \([^{ ].*\)|base: $PWD/$(dirname "$f")/\1|" "$f" >"$seeds/$(basename "$f")"
    done
    printf 'base:\n  trajectory: {type: circle, radius: 1.0, speed: 0.2}\n  simulation: {dt: 0.01, duration: 2}\ngrid:\n  controller.gain: [1, 2]\n  seed: {count: 3}\n#SET initial_pose=[1.1,0,0]\n' >"$seeds/inline.yaml"
    # A CSV reference and fault profiles in the base, so that the files read and the profile checks are reached.
    printf 'base:\n  trajectory: {type: csv, file: %s/scenarios/examples/csv_reference.csv}\n  faults:\n    - {wheel: 2, type: ramp, health: 0.5, onset: 1.0, duration: 0.5}\n    - {wheel: 3, type: intermittent, health: 0.2, onset: 0.5, period: 0.2, duty: 0.3}\n    - {wheel: 4, type: stuck, speed: 2.0, onset: 1.5}\n  simulation: {dt: 0.01, duration: 3}\ngrid:\n  controller.allocation: [pinv, weighted_pinv]\n  seed: {count: 2}\n' "$PWD" >"$seeds/csv_profiles.yaml"
    printf 'base:\n  trajectory: {type: circle, radius: 1.0, speed: 0.2}\n  plant: {type: dynamic, motor: {period: 0.001}}\n  faults: [{wheel: 2, type: locked, onset: 0.5}]\n  simulation: {dt: 0.01, duration: 1}\ngrid:\n  plant.friction: [0.5, 0.9]\n  faults.0.type: [locked, free_rolling]\n' >"$seeds/dynamic.yaml"
    ;;
  merge)
    scripts/build.sh >/dev/null
    printf 'base:\n  trajectory: {type: circle, radius: 1.0, speed: 0.2}\n  simulation: {dt: 0.01, duration: 2}\ngrid:\n  name: ["a\\nb", c]\n  controller.gain: [1, 2, 3]\n' >"$seeds/s.yaml"
    for n in 1 2 3; do
      for i in $(seq 1 $n); do build/ftcsim sweep "$seeds/s.yaml" -q --shard "$i/$n" --out "$seeds/run$n/s$i" || [[ $? -eq 4 ]]; done
      for i in $(seq 1 $n); do
        for f in sweep.json runs.csv runs.jsonl; do printf '#FILE s%s/%s\n' "$i" "$f"; cat "$seeds/run$n/s$i/$f"; done
      done >"$seeds/merge$n.txt"
      rm -rf "$seeds/run$n"
    done
    rm "$seeds/s.yaml"
    ;;
esac
"$bin" "$out/corpus-$target" "$seeds" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
  -rss_limit_mb=2048 -artifact_prefix="$out/findings-$target/" -print_final_stats=1 2>&1 | tail -n 25
