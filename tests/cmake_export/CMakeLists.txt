# A tiny outside project that finds the installed pullbounds package.
cmake_minimum_required(VERSION 3.20)
project(pullbounds_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(pullbounds 0.2 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE pullbounds::runtime)
