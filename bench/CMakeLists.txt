# Built in CI so that they keep compiling; run only through scripts/bench.sh.
add_executable(ftcsim_bench bench_step.cpp)
target_link_libraries(ftcsim_bench PRIVATE ftcsim::core benchmark::benchmark ftcsim_warnings)
# Sweep preparation and the single-run step rate of a sweep's own cases (scripts/bench.sh).
add_executable(ftcsim_bench_sweep bench_sweep.cpp)
target_link_libraries(ftcsim_bench_sweep PRIVATE ftcsim::io ftcsim_warnings)
