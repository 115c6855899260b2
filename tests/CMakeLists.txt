include(Catch)

add_executable(ftcsim_tests
  test_main.cpp
  test_kinematics.cpp
  test_simulate.cpp
  test_allocation.cpp
  test_reference.cpp
  test_guidance.cpp
  test_control.cpp
  test_plant.cpp
  test_actuators.cpp
  test_integrator.cpp
  test_metrics.cpp
  test_scenario.cpp
  test_io.cpp
  test_cli.cpp
  test_sweep.cpp
  test_output_dir.cpp
  test_underactuated.cpp
  test_unicycle.cpp
  test_fdi.cpp
  test_paths.cpp
  test_sensors.cpp
  test_dynamics.cpp
  test_fdi_dynamic.cpp
  test_pose_error.cpp
  test_plugin.cpp
  test_stepper.cpp
  test_batch.cpp)
# The sweep layer's internal header, for its groups.csv builder.
target_include_directories(ftcsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/io/batch)
target_link_libraries(ftcsim_tests PRIVATE ftcsim::io ftcsim::core Catch2::Catch2 nlohmann_json::nlohmann_json ftcsim_warnings)
target_compile_definitions(ftcsim_tests PRIVATE
  FTCSIM_BIN="$<TARGET_FILE:ftcsim>"
  FTCSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ftcsim_tests ftcsim)
# Every test has a timeout, generous for the sanitizer build (about 4x slower than Release).
set(FTCSIM_UNIT_TEST_TIMEOUT_S 300)
set(FTCSIM_SCRIPT_TEST_TIMEOUT_S 900)
catch_discover_tests(ftcsim_tests PROPERTIES TIMEOUT ${FTCSIM_UNIT_TEST_TIMEOUT_S})

add_test(NAME sweep_shard_scripts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sweep_scripts.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME paper_tables_match_committed_results
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/paper_tables.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME allocation_limits_never_exceeded_and_tables_match
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/allocation_limits.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME two_fault_numbers_hold_and_tables_match
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/two_fault.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME benchmark_tables_match_committed_results
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/benchmark.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME every_example_runs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/examples.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME bad_and_good_input_files
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/bad_inputs.sh $<TARGET_FILE:ftcsim> ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_test(NAME report_output_directory_and_labels
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_output.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})
add_test(NAME report_baseline_ratios_and_worst_configurations
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_baseline.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME interrupt_leaves_no_partial_file
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/interrupt.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(interrupt_leaves_no_partial_file PROPERTIES RUN_SERIAL TRUE)

add_test(NAME figures_are_valid_png_and_svg
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/figures.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(figures_are_valid_png_and_svg PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME fdi_numbers_hold_with_20_seeds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/fdi.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME dynamic_detection_numbers_hold_with_10_seeds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/dynamic_detection.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})

add_test(NAME slurm_array_job_and_merge_on_a_local_cluster
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/slurm_cluster.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_array_job_and_merge_on_a_local_cluster PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

add_test(NAME report_renders_in_headless_chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(report_renders_in_headless_chromium PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME core_includes_no_io_or_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/layers.sh ${PROJECT_SOURCE_DIR})

set_tests_properties(sweep_shard_scripts paper_tables_match_committed_results
  allocation_limits_never_exceeded_and_tables_match two_fault_numbers_hold_and_tables_match every_example_runs
  benchmark_tables_match_committed_results
  bad_and_good_input_files interrupt_leaves_no_partial_file figures_are_valid_png_and_svg
  fdi_numbers_hold_with_20_seeds core_includes_no_io_or_cli slurm_array_job_and_merge_on_a_local_cluster
  report_renders_in_headless_chromium
  PROPERTIES TIMEOUT ${FTCSIM_SCRIPT_TEST_TIMEOUT_S})

add_test(NAME every_example_matches_the_previous_release
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/regression.sh $<TARGET_FILE:ftcsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(every_example_matches_the_previous_release PROPERTIES TIMEOUT ${FTCSIM_SCRIPT_TEST_TIMEOUT_S})

add_test(NAME installed_core_links_from_another_project
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${FTCSIM_SANITIZE})
set_tests_properties(installed_core_links_from_another_project PROPERTIES TIMEOUT ${FTCSIM_SCRIPT_TEST_TIMEOUT_S})

# The output scripts' shared module and paper.py's cell classification (tests/python, Debian python3-pytest).
add_test(NAME python_scripts_shared_module_and_paper_classification
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
          --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/module)
set_tests_properties(python_scripts_shared_module_and_paper_classification PROPERTIES TIMEOUT ${FTCSIM_SCRIPT_TEST_TIMEOUT_S})
# The Python module (docs/python.md) against the CLI: the same error messages, summaries and time series.
if(FTCSIM_PYTHON_BUILT)
  add_test(NAME python_module_equals_the_cli
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/module)
  set_tests_properties(python_module_equals_the_cli PROPERTIES TIMEOUT ${FTCSIM_SCRIPT_TEST_TIMEOUT_S}
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FTCSIM_BIN=$<TARGET_FILE:ftcsim>;FTCSIM_BUILD_DIR=${PROJECT_BINARY_DIR}")
endif()

# The dynamic plant against an independent implementation of its equations (scipy's stiff solver; Debian
# python3-scipy, python3-numpy): five manoeuvres and a second fault within 1e-3 of the path (docs/dynamics.md).
add_test(NAME dynamic_plant_matches_an_independent_implementation
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/dynamic_reference.py $<TARGET_FILE:ftcsim>)
set_tests_properties(dynamic_plant_matches_an_independent_implementation PROPERTIES TIMEOUT ${FTCSIM_SCRIPT_TEST_TIMEOUT_S})
