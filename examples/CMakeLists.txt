# The README's C++ examples as a project of their own, built against an
# installed pullbounds (cmake -S examples -B B -DCMAKE_PREFIX_PATH=PREFIX).
# make test builds and runs them (tests/examples_test.sh).
cmake_minimum_required(VERSION 3.20)
project(pullbounds_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(pullbounds 0.2 REQUIRED)
foreach(example load_table propagate_path)
  add_executable(${example} cpp/${example}.cpp)
  target_link_libraries(${example} PRIVATE pullbounds::runtime)
endforeach()
