# One thin main per stage binary; the work lives in pullbounds::core.
add_library(pullbounds_cli STATIC cli.cpp plan_csv.cpp json_output.cpp)
target_include_directories(pullbounds_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# --version, HDF5 error printing; the JSON lines of query and plan (core's result types).
target_link_libraries(pullbounds_cli PRIVATE pullbounds::core pullbounds::runtime pullbounds_runtime_internal)

# Man pages from each binary's --help and --version (help2man, from Debian:
# tools/install_deps.sh --docs), built with the binaries when help2man is
# present and installed into share/man/man1 by cmake --install.
find_program(PULLBOUNDS_HELP2MAN help2man)
set(pullbounds_man_pages)

function(pullbounds_add_stage name source description)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pullbounds::core pullbounds_cli pullbounds_runtime_internal)
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(PULLBOUNDS_HELP2MAN)
    set(page ${PROJECT_BINARY_DIR}/man/${name}.1)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
      COMMAND ${PULLBOUNDS_HELP2MAN} --no-info --no-discard-stderr "--name=${description}"
              --section=1 --manual=pullbounds --output=${page} $<TARGET_FILE:${name}>
      DEPENDS ${name} VERBATIM)
    set(pullbounds_man_pages ${pullbounds_man_pages} ${page} PARENT_SCOPE)
    install(FILES ${page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()
endfunction()

pullbounds_add_stage(pullbounds-discretize discretize_main.cpp "discretise a config's objects into support points")
pullbounds_add_stage(pullbounds-query query_main.cpp "exact rotation bounds of a pulled object at given pull directions")
pullbounds_add_stage(pullbounds-sweep sweep_main.cpp "solve and certify every bound curve of a config")
pullbounds_add_stage(pullbounds-merge merge_main.cpp "join the shards of a sweep")
pullbounds_add_stage(pullbounds-fit fit_main.cpp "fit proven Fourier series to a sweep and write the table")
pullbounds_add_stage(pullbounds-diff diff_main.cpp "compare every number two bound tables hold")
pullbounds_add_stage(pullbounds-simulate simulate_main.cpp "true quasi-static pulling motion beside its guaranteed bounds")
pullbounds_add_stage(pullbounds-report report_main.cpp "the paper's Table I: distances to convergence")
pullbounds_add_stage(pullbounds-plan plan_main.cpp "plan a pull that provably reaches a goal pose")
target_link_libraries(pullbounds-plan PRIVATE pullbounds::clutter)
pullbounds_add_stage(pullbounds-clutter-experiment clutter_experiment_main.cpp "simulated pulling among obstacles")
target_link_libraries(pullbounds-clutter-experiment PRIVATE pullbounds::clutter)
pullbounds_add_stage(pullbounds-experiment experiment_main.cpp "simulated tabletop pulling trials")
pullbounds_add_stage(pullbounds-verify verify_main.cpp "check bound tables as every loader does, or recompute them")
pullbounds_add_stage(pullbounds-outer outer_main.cpp "inner and outer bounds: the discretisation error")

if(PULLBOUNDS_HELP2MAN)
  add_custom_target(pullbounds_man ALL DEPENDS ${pullbounds_man_pages})
endif()
