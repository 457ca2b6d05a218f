# pullbounds::clutter — the planner among obstacles (OMPL's SST over the
# certified bound propagation). Its own library so that the runtime library
# never depends on OMPL (or Boost, which OMPL's headers need).
add_library(pullbounds_clutter STATIC src/clutter_planner.cpp)
add_library(pullbounds::clutter ALIAS pullbounds_clutter)
target_include_directories(pullbounds_clutter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pullbounds_clutter SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# libompl alone: Debian's omplConfig lists Boost's libraries too, whose
# development links (libboost-filesystem-dev, ...) libompl-dev does not pull
# in; libompl.so carries its own dependencies.
find_library(PULLBOUNDS_OMPL_LIBRARY ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
target_link_libraries(pullbounds_clutter PUBLIC pullbounds_runtime PRIVATE ${PULLBOUNDS_OMPL_LIBRARY})
