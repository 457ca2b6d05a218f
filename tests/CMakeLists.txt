find_package(GTest REQUIRED)
include(GoogleTest)

add_library(pullbounds_test_support STATIC support/random_cases.cpp support/bound_checks.cpp support/cor_oracle.cpp support/cor_probe.cpp)
target_include_directories(pullbounds_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pullbounds_test_support PUBLIC pullbounds::core GTest::gtest)

# One *_test.cpp per unit: pullbounds_add_test(NAME [ctest properties...]) builds NAME.cpp.
# GoogleTest and Eigen are parsed once for all tests: the first test builds a
# precompiled header the others reuse (same flags and definitions).
set(PULLBOUNDS_TEST_PCH_OWNER "")
# Test code only drives the libraries (built at full optimisation) and checks
# results: -O1 compiles GoogleTest's templates ~30% faster, which is most of
# make test's budget on a 2-core machine.
function(pullbounds_add_test name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -O1)
  if(PULLBOUNDS_TEST_PCH_OWNER STREQUAL "")
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Eigen/Core> <string> <vector>)
    set(PULLBOUNDS_TEST_PCH_OWNER ${name} PARENT_SCOPE)
  else()
    target_precompile_headers(${name} REUSE_FROM ${PULLBOUNDS_TEST_PCH_OWNER})
  endif()
  target_link_libraries(${name} PRIVATE pullbounds_test_support pullbounds_runtime_internal GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PULLBOUNDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PULLBOUNDS_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${ARGN})
endfunction()

# The smoke config's sweep, computed once per ctest run by the stage binary
# and read by the pipeline tests (each test is its own process: computing it
# in each cost ~25 CPU-s of make test). Run directly, sweep_test, fourier_fit_test and table_writer_test compute
# it itself (PULLBOUNDS_SMOKE_SWEEP unset).
set(PULLBOUNDS_SMOKE_SWEEP ${PROJECT_BINARY_DIR}/test_data/smoke.sweep.h5)
add_test(NAME smoke_sweep_fixture
         COMMAND ${CMAKE_COMMAND} -E env bash -c "mkdir -p ${PROJECT_BINARY_DIR}/test_data && \
                 ${PROJECT_BINARY_DIR}/bin/pullbounds-sweep ${PROJECT_SOURCE_DIR}/configs/smoke.yaml -o ${PULLBOUNDS_SMOKE_SWEEP} --threads 2")
set_tests_properties(smoke_sweep_fixture PROPERTIES FIXTURES_SETUP smoke_sweep TIMEOUT 300)

pullbounds_add_test(fourier_test)
pullbounds_add_test(geometry_test)
pullbounds_add_test(config_test)
pullbounds_add_test(moment_test)
pullbounds_add_test(simplex_test)
pullbounds_add_test(parallel_for_test)
pullbounds_add_test(atomic_output_test)
pullbounds_add_test(fuzz_test)
pullbounds_add_test(solver_properties_test)
pullbounds_add_test(cell_solver_test)
pullbounds_add_test(omega_cover_test)
pullbounds_add_test(cell_domination_test)
pullbounds_add_test(cell_moment_test)
pullbounds_add_test(outer_cells_test)
pullbounds_add_test(outer_envelope_test)
pullbounds_add_test(outer_solver_test)
pullbounds_add_test(dual_qp_test)
pullbounds_add_test(shipped_tables_test)
pullbounds_add_test(fast_vs_reference_test)
pullbounds_add_test(solver_matrix_test)
pullbounds_add_test(derived_constants_test)
pullbounds_add_test(cor_interpolation_test)
pullbounds_add_test(float_certificates_test)
pullbounds_add_test(cli_test)
target_link_libraries(cli_test PRIVATE pullbounds_cli)  # the JSON formatters
foreach(pipeline_unit sweep_test fourier_fit_test table_writer_test half_turn_test)
  pullbounds_add_test(${pipeline_unit} FIXTURES_REQUIRED smoke_sweep ENVIRONMENT PULLBOUNDS_SMOKE_SWEEP=${PULLBOUNDS_SMOKE_SWEEP})
endforeach()
pullbounds_add_test(propagation_test)
pullbounds_add_test(pull_step_test)
pullbounds_add_test(path_test)
pullbounds_add_test(tabulated_curve_test)
pullbounds_add_test(cell_envelope_test)
pullbounds_add_test(linear_bound_test)
pullbounds_add_test(guarantee_test)
pullbounds_add_test(report_test)
pullbounds_add_test(dubins_test)
pullbounds_add_test(box_qp_test)
pullbounds_add_test(pull_ddp_test)
pullbounds_add_test(planner_test)
pullbounds_add_test(swept_footprint_test)
pullbounds_add_test(planner_goal_test)
pullbounds_add_test(clutter_planner_test)
target_link_libraries(clutter_planner_test PRIVATE pullbounds::clutter)
pullbounds_add_test(online_object_test)
pullbounds_add_test(pulling_experiment_test)

# find_package(pullbounds) from an outside project against the installed runtime.
add_test(NAME cmake_export_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${PROJECT_SOURCE_DIR}/tables/acrylic.h5)
set_tests_properties(cmake_export_consumer PROPERTIES TIMEOUT 300)

# Damaged tables (coefficient scaled, fit lifted, sample changed, fits swapped,
# attribute deleted, truncations, bit flips) are refused by every loader.
add_test(NAME damaged_tables
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/damaged_tables_test.py
                 ${PROJECT_SOURCE_DIR}/tables/acrylic.h5 ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/damaged_tables)
set_tests_properties(damaged_tables PROPERTIES TIMEOUT 300)

# Hostile command lines, configs, paths and tables for every stage binary:
# refused with a clean exit and one line, nothing left behind.
add_test(NAME hostile_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_cli_test.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/hostile_cli)
set_tests_properties(hostile_cli PROPERTIES TIMEOUT 600)

# The Python module against the stage binaries and tools/read_table.py, and
# the README's Python examples as written.
if(PULLBOUNDS_BUILD_PYTHON)
  # In an AddressSanitizer build (make sanitize) the module links libasan, which
  # must be the first library of the process: the interpreter does not link it,
  # so it is preloaded. The interpreter's own allocations are not instrumented
  # and look like leaks at exit, so leak checking is left to the C++ tests.
  set(pullbounds_python_sanitizer_env)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    # libstdc++ too: ASan resolves its __cxa_throw interceptor when it starts,
    # and the interpreter would load libstdc++ only later, with the module.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE pullbounds_asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE pullbounds_cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(pullbounds_python_sanitizer_env
        "LD_PRELOAD=${pullbounds_asan_runtime}:${pullbounds_cxx_runtime}"
        "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1")
  endif()
  add_test(NAME python_module
           COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_module_test.py
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/python_module_test)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;${pullbounds_python_sanitizer_env}")
  # Tampered, re-signed tables: every loader refuses every one (tables/SCHEMA.md).
  add_test(NAME table_corpus
           COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/table_corpus_test.py
                   ${PROJECT_SOURCE_DIR}/tables/acrylic.h5 ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/python ${PROJECT_BINARY_DIR}/table_corpus)
  set_tests_properties(table_corpus PROPERTIES TIMEOUT 300)
  if(pullbounds_python_sanitizer_env)
    set_tests_properties(table_corpus PROPERTIES ENVIRONMENT "${pullbounds_python_sanitizer_env}")
  endif()
endif()

# The documentation is checked like the code: docs/cli.md is every binary's
# --help; no commit hashes, timing diaries, references outside the repository
# or broken links in the sources and docs, and a README of at most 200 lines.
add_test(NAME cli_reference
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/cli_reference.py ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/docs/cli.md --check)
add_test(NAME hygiene COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_hygiene.py ${PROJECT_SOURCE_DIR})
if(PULLBOUNDS_BUILD_PYTHON)
  # Every public name of the Python module has a docstring (make docs renders them).
  add_test(NAME python_docstrings COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/python_docs.py)
  set_tests_properties(python_docstrings PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;${pullbounds_python_sanitizer_env}")
  # The README's quick start and examples/ as written, against the installed package.
  add_test(NAME examples
           COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.py ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/examples_test)
  set_tests_properties(examples PROPERTIES TIMEOUT 600 ENVIRONMENT "${pullbounds_python_sanitizer_env}")
endif()
if(PULLBOUNDS_BUILD_PYTHON)
  # A first day with the package: pip install into a venv, shipped tables, a
  # new object's certified table, both plan routes, replay and plot.
  add_test(NAME python_package
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_package_test.py ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/python_package_test)
  # Alone: its pip install runs `cmake --build` on this build tree, which
  # relinks libpullbounds_runtime when the commit changed since the build (the
  # library embeds it), and a test loading the library meanwhile failed with
  # "file too short".
  set_tests_properties(python_package PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
