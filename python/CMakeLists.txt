# The Python package `pullbounds` (python/pullbounds/): the extension
# `pullbounds._core` (pybind11 from Debian's pybind11-dev), the pure-Python
# parts, the h5py reader as `pullbounds.read_table` (tools/read_table.py) and
# type stubs, assembled into build/python/pullbounds/ (PYTHONPATH=build/python)
# and installed by cmake --install into the interpreter's layout under the
# prefix (dist-packages for Debian's system prefixes, site-packages elsewhere);
# pip builds the same through setup.py (pyproject.toml).
# The extension is built for Debian's python3 (the one whose numpy and h5py
# install_deps.sh installs), not for whatever python3 comes first on PATH
# (pyenv shims and virtualenvs would get a module they cannot import).
# -DPYTHON_EXECUTABLE=... chooses another interpreter.
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
endif()
find_package(pybind11 2.6 CONFIG REQUIRED)
set(pullbounds_package_dir ${PROJECT_BINARY_DIR}/python/pullbounds)
# A build tree from before the package (0.2.0) holds a top-level module and
# read_table.py there; they would shadow the package's and the source's.
file(GLOB pullbounds_stale_python ${PROJECT_BINARY_DIR}/python/pullbounds.*.so ${PROJECT_BINARY_DIR}/python/read_table.py)
if(pullbounds_stale_python)
  file(REMOVE ${pullbounds_stale_python})
endif()
pybind11_add_module(pullbounds_python MODULE NO_EXTRAS core_module.cpp table_bindings.cpp object_bindings.cpp)
target_link_libraries(pullbounds_python PRIVATE pullbounds::core pullbounds::runtime pullbounds::clutter)
# $ORIGIN first: a wheel carries libpullbounds_runtime beside the extension;
# an installed package finds it in PREFIX/lib (four levels up).
set_target_properties(pullbounds_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${pullbounds_package_dir}
  BUILD_RPATH "$ORIGIN"
  INSTALL_RPATH "$ORIGIN;$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")
# The bindings only marshal arrays and calls (the numerics are in core, built
# at full optimisation): -O1 compiles the pybind11 templates ~25% faster.
target_compile_options(pullbounds_python PRIVATE -O1)

# The pure-Python files, copied at configure time (and again when they change).
set(pullbounds_python_files __init__.py _data.py _core.pyi py.typed)
foreach(f ${pullbounds_python_files})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/pullbounds/${f} ${pullbounds_package_dir}/${f} COPYONLY)
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/tools/read_table.py ${pullbounds_package_dir}/read_table.py COPYONLY)
# In the build tree only: where the shipped tables and configs are (the
# source tree); an installed package finds them under PREFIX/share/pullbounds.
file(WRITE ${pullbounds_package_dir}/_source_dir.txt "${PROJECT_SOURCE_DIR}\n")

# Debian's interpreter searches PREFIX/lib/python3/dist-packages for /usr and
# PREFIX/lib/python3.X/dist-packages for /usr/local; other prefixes (and
# other distributions) use site-packages.
execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import sys; print(f'{sys.version_info[0]}.{sys.version_info[1]}')"
                OUTPUT_VARIABLE pullbounds_python_version OUTPUT_STRIP_TRAILING_WHITESPACE)
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr" AND EXISTS /usr/lib/python3/dist-packages)
  set(pullbounds_default_python_dir "lib/python3/dist-packages")
elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr/local" AND EXISTS /usr/lib/python3/dist-packages)
  set(pullbounds_default_python_dir "lib/python${pullbounds_python_version}/dist-packages")
else()
  set(pullbounds_default_python_dir "lib/python${pullbounds_python_version}/site-packages")
endif()
set(PULLBOUNDS_PYTHON_INSTALL_DIR "${pullbounds_default_python_dir}"
    CACHE STRING "Where cmake --install puts the Python package (relative to the prefix)")
install(TARGETS pullbounds_python LIBRARY DESTINATION ${PULLBOUNDS_PYTHON_INSTALL_DIR}/pullbounds)
foreach(f ${pullbounds_python_files})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/pullbounds/${f} DESTINATION ${PULLBOUNDS_PYTHON_INSTALL_DIR}/pullbounds)
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/tools/read_table.py DESTINATION ${PULLBOUNDS_PYTHON_INSTALL_DIR}/pullbounds)
