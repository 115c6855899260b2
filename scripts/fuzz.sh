#!/usr/bin/env bash
# Builds the libFuzzer target (clang 14, -fsanitize=fuzzer,address,undefined) and runs it for a bounded time,
# seeded from scenarios/ and tests/data/. Findings go to build-fuzz/findings/; the exit code is non-zero then.
# Usage: scripts/fuzz.sh [SECONDS]   (default 60; the corpus in build-fuzz/corpus grows across runs)
set -euo pipefail
cd "$(dirname "$0")/.."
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
mkdir -p "$out/corpus" "$out/findings"
cmake -DSRC="$PWD" -DOUT="$out/version.cpp" -DVERSION=fuzz -P cmake/version.cmake
srcs=(src/core/*.cpp src/core/allocation/*.cpp src/io/*.cpp "$out/version.cpp" fuzz/fuzz_scenario.cpp)
if [[ ! -x $out/fuzz_scenario ]] || [[ -n $(find src include fuzz -newer "$out/fuzz_scenario" -print -quit) ]]; then
  echo "fuzz: building $out/fuzz_scenario" >&2
  clang++-14 -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -Iinclude -I/usr/include/eigen3 "${srcs[@]}" -lyaml-cpp -lfmt -lpthread -o "$out/fuzz_scenario"
fi
seeds=$(mktemp -d)
trap 'rm -rf "$seeds"' EXIT
find scenarios tests/data -name '*.yaml' -exec cp --backup=numbered -t "$seeds" {} +
"$out/fuzz_scenario" "$out/corpus" "$seeds" -max_total_time="$seconds" -max_len=16384 -timeout=10 \
  -rss_limit_mb=2048 -artifact_prefix="$out/findings/" -print_final_stats=1 2>&1 | tail -n 25
