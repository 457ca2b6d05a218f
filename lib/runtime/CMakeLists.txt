# pullbounds::runtime — the tiny library planners link: HDF5 (private) and Eigen only.
# It must never depend on CGAL, yaml-cpp or OpenMP.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/pullbounds/version.h @ONLY)
add_custom_target(pullbounds_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${PROJECT_BINARY_DIR}/generated/pullbounds/git_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/pullbounds/git_commit.h
  COMMENT "Recording git commit")

# The HDF5 codec and the digest, shared with the core library's writers (one
# schema, one codec): a static library of their own, linked privately into the
# runtime (hidden there) and by core, so that the shared library exports only
# the public API (include/pullbounds, PULLBOUNDS_PUBLIC_BEGIN in each header).
add_library(pullbounds_runtime_internal STATIC
  src/h5io.cpp
  src/cell_set_io.cpp
  src/sha256.cpp
  src/table_digest.cpp
)
set_target_properties(pullbounds_runtime_internal PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(pullbounds_runtime_internal
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/internal ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
target_include_directories(pullbounds_runtime_internal SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(pullbounds_runtime_internal PUBLIC ${HDF5_C_DEFINITIONS})
target_link_libraries(pullbounds_runtime_internal PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES})
add_dependencies(pullbounds_runtime_internal pullbounds_git_commit)

add_library(pullbounds_runtime SHARED
  src/fourier.cpp
  src/table.cpp
  src/table_diff.cpp
  src/version.cpp
  src/path.cpp
  src/propagation.cpp
  src/pull_step.cpp
  src/tabulated_curve.cpp
  src/cell_envelope.cpp
  src/linear_bound.cpp
  src/cell_domination.cpp
  src/dubins.cpp
  src/pull_ddp.cpp
  src/planner.cpp
  src/scene.cpp
  src/swept_footprint.cpp
)
add_library(pullbounds::runtime ALIAS pullbounds_runtime)
add_dependencies(pullbounds_runtime pullbounds_git_commit)
set_target_properties(pullbounds_runtime PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  OUTPUT_NAME pullbounds_runtime
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME runtime)
target_include_directories(pullbounds_runtime
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/internal)
find_package(Threads REQUIRED)
target_link_libraries(pullbounds_runtime
  PRIVATE Threads::Threads $<BUILD_INTERFACE:pullbounds_runtime_internal>
  PUBLIC Eigen3::Eigen
  PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(pullbounds_runtime SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(pullbounds_runtime PRIVATE ${HDF5_C_DEFINITIONS})


include(CMakePackageConfigHelpers)
install(TARGETS pullbounds_runtime EXPORT pullboundsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/pullbounds DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/pullbounds/version.h
              ${PROJECT_BINARY_DIR}/generated/pullbounds/git_commit.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pullbounds)
install(EXPORT pullboundsTargets NAMESPACE pullbounds::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pullbounds)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pullboundsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pullboundsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pullbounds)
# While the major version is 0, a minor release may change the API: a
# project asking for 0.2 gets 0.2.x only.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(pullbounds_compatibility SameMinorVersion)
else()
  set(pullbounds_compatibility SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pullboundsConfigVersion.cmake
  COMPATIBILITY ${pullbounds_compatibility})
# pkg-config (pkg-config --cflags --libs pullbounds) for builds without CMake;
# relocatable: the prefix is found from the .pc file's own place
# (PREFIX/LIBDIR/pkgconfig), whatever --prefix cmake --install is given.
set(pullbounds_pc_prefix "\${pcfiledir}/..")
string(REPLACE "/" ";" pullbounds_libdir_parts "${CMAKE_INSTALL_LIBDIR}")
foreach(part ${pullbounds_libdir_parts})
  string(APPEND pullbounds_pc_prefix "/..")
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/pullbounds.pc.in ${PROJECT_BINARY_DIR}/pullbounds.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/pullbounds.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${PROJECT_BINARY_DIR}/pullboundsConfig.cmake
              ${PROJECT_BINARY_DIR}/pullboundsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pullbounds)
