#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite through ctest: once on the Release build,
# then once more with AddressSanitizer and UndefinedBehaviorSanitizer (-DFTCSIM_SANITIZE=ON, build-asan/).
# Prints how long each part took.
set -euo pipefail
cd "$(dirname "$0")/.."
part() { echo "test.sh: $1: $((SECONDS - start)) s"; start=$SECONDS; }
start=$SECONDS
scripts/install-deps.sh --test
part "install"
scripts/build.sh -DFTCSIM_WERROR=ON
part "Release build"
ctest --test-dir build --output-on-failure --no-tests=error -j"$(nproc)"
part "tests (Release)"
# Warnings are errors in the Release build only: under -fsanitize GCC 12 reports -Wmaybe-uninitialized inside
# libstdc++ (std::function in std::regex), a false positive of the instrumented code.
# -g1: line tables only, which is what the sanitizers' stack traces print; with full -g a test file took 1.46x as
# long (docs/performance.md, "Build time").
cmake -S . -B build-asan -DFTCSIM_SANITIZE=ON -DFTCSIM_WERROR=OFF -DFTCSIM_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" >/dev/null
cmake --build build-asan -j"$(nproc)"
part "ASan+UBSan build"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure --no-tests=error -j"$(nproc)"
part "tests (ASan+UBSan)"
