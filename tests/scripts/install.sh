#!/usr/bin/env bash
# cmake --install puts the CLI, the core and its package config under a prefix; a project outside the tree then
# finds it with find_package(ftcsim), links ftcsim::core, and runs a model through it.
set -euo pipefail
build=$1
src=$2
sanitize=${3:-OFF}  # a sanitizer build's library needs the same flags in the program that links it
flags=()
[[ $sanitize == ON ]] && flags=(-DCMAKE_CXX_FLAGS="-fsanitize=address,undefined" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
[[ -x $work/prefix/bin/ftcsim ]] || { echo "FAIL: bin/ftcsim not installed"; exit 1; }
[[ -f $work/prefix/include/ftcsim/core/simulate.hpp ]] || { echo "FAIL: core headers not installed"; exit 1; }
cmake -S "$src/tests/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" "${flags[@]}" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
"$work/prefix/bin/ftcsim" --version
echo "install: find_package(ftcsim) and ftcsim::core work from outside the tree"
