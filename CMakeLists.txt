cmake_minimum_required(VERSION 3.20)
# The one place the version number lives; version.h and the package config read it.
project(pullbounds VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(CTest)
# Before any target: install-interface include paths use CMAKE_INSTALL_INCLUDEDIR.
include(GNUInstallDirs)
option(PULLBOUNDS_BUILD_PIPELINE "Build the core library and pipeline stages (CGAL, yaml-cpp, OpenMP)" ON)
option(PULLBOUNDS_BUILD_BENCH "Build the timing harness (make bench)" ON)
option(PULLBOUNDS_BUILD_PYTHON "Build the Python module pullbounds (pybind11)" ON)

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Bit-identical results at any thread count: Eigen would otherwise run its
# large products on OpenMP threads when called outside a parallel region
# (e.g. pullbounds-fit --threads 1), summing in a different order than the
# same product inside a parallel region. Our parallelism is over tasks.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)
find_package(HDF5 REQUIRED COMPONENTS C)

add_subdirectory(lib/runtime)
if(PULLBOUNDS_BUILD_PIPELINE)
  find_package(yaml-cpp REQUIRED)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  find_package(CGAL REQUIRED)
  add_subdirectory(lib/core)
  # The planner among obstacles (lib/clutter): OMPL, behind its own target.
  find_package(ompl REQUIRED)
  add_subdirectory(lib/clutter)
  add_subdirectory(pipeline)
  if(PULLBOUNDS_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  if(PULLBOUNDS_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()

# The shipped tables and configs, for pullbounds.shipped_table() and for
# users of an installed prefix: PREFIX/share/pullbounds/{tables,configs}.
install(FILES tables/acrylic.h5 tables/mit.h5 tables/SCHEMA.md DESTINATION ${CMAKE_INSTALL_DATADIR}/pullbounds/tables)
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pullbounds/configs)
