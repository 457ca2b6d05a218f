# One thin main per stage binary; the work lives in pullbounds::core.
add_library(pullbounds_cli STATIC cli.cpp)
target_include_directories(pullbounds_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pullbounds_cli PRIVATE pullbounds::runtime pullbounds_runtime_internal)  # --version; HDF5 error printing

function(pullbounds_add_stage name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pullbounds::core pullbounds_cli pullbounds_runtime_internal)
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

pullbounds_add_stage(pullbounds-discretize discretize_main.cpp)
pullbounds_add_stage(pullbounds-query query_main.cpp)
pullbounds_add_stage(pullbounds-sweep sweep_main.cpp)
pullbounds_add_stage(pullbounds-merge merge_main.cpp)
pullbounds_add_stage(pullbounds-fit fit_main.cpp)
pullbounds_add_stage(pullbounds-diff diff_main.cpp)
pullbounds_add_stage(pullbounds-simulate simulate_main.cpp)
pullbounds_add_stage(pullbounds-report report_main.cpp)
pullbounds_add_stage(pullbounds-plan plan_main.cpp)
pullbounds_add_stage(pullbounds-experiment experiment_main.cpp)
pullbounds_add_stage(pullbounds-verify verify_main.cpp)
pullbounds_add_stage(pullbounds-outer outer_main.cpp)
