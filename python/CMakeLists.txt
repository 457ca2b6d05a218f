# The Python module `pullbounds` (pybind11 from Debian's pybind11-dev),
# built into build/python/ and installed into PREFIX/lib/python3.X/site-packages.
# The module is built for Debian's python3 (the one whose numpy and h5py
# install_deps.sh installs), not for whatever python3 comes first on PATH
# (pyenv shims and virtualenvs would get a module they cannot import).
# -DPYTHON_EXECUTABLE=... chooses another interpreter.
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
endif()
find_package(pybind11 2.6 CONFIG REQUIRED)
pybind11_add_module(pullbounds_python MODULE NO_EXTRAS module.cpp table_bindings.cpp object_bindings.cpp)
target_link_libraries(pullbounds_python PRIVATE pullbounds::core pullbounds::runtime)
set_target_properties(pullbounds_python PROPERTIES
  OUTPUT_NAME pullbounds
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  INSTALL_RPATH "$ORIGIN/../..")
set(PULLBOUNDS_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the Python module (relative to the prefix)")
install(TARGETS pullbounds_python LIBRARY DESTINATION ${PULLBOUNDS_PYTHON_INSTALL_DIR})
# tools/read_table.py (h5py only, no build needed) beside the module, so that
# `import read_table` works wherever the module does.
configure_file(${PROJECT_SOURCE_DIR}/tools/read_table.py ${PROJECT_BINARY_DIR}/python/read_table.py COPYONLY)
install(FILES ${PROJECT_SOURCE_DIR}/tools/read_table.py DESTINATION ${PULLBOUNDS_PYTHON_INSTALL_DIR})
# The bindings only marshal arrays and calls (the numerics are in core, built
# at full optimisation): -O1 compiles the pybind11 templates ~25% faster.
target_compile_options(pullbounds_python PRIVATE -O1)
