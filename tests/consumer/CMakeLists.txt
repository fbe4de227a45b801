# A separate project that uses an installed navcore through find_package:
# checks the exported package (targets, include paths, dependencies).
cmake_minimum_required(VERSION 3.22)
project(navcore_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(navcore 0.1 REQUIRED)
add_executable(navcore_consumer main.cpp)
target_link_libraries(navcore_consumer PRIVATE navcore::navcore navcore::io navcore::box2d)
