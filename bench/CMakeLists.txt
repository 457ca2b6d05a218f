# Timing harness (prints ratios; never a timed unit test).
add_executable(pullbounds-bench solver_bench.cpp)
target_link_libraries(pullbounds-bench PRIVATE pullbounds::core)
target_compile_definitions(pullbounds-bench PRIVATE PULLBOUNDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(pullbounds-runtime-bench runtime_bench.cpp)
target_link_libraries(pullbounds-runtime-bench PRIVATE pullbounds::core)
target_compile_definitions(pullbounds-runtime-bench PRIVATE PULLBOUNDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
