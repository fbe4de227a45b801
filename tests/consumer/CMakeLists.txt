# A separate project that uses navcore the two ways a game does: an installed
# package through find_package(navcore) (the default), or the source tree
# through add_subdirectory (-DNAVCORE_SOURCE_DIR=...). Checks the exported
# targets, include paths and dependencies.
cmake_minimum_required(VERSION 3.22)
project(navcore_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(NAVCORE_SOURCE_DIR)
  add_subdirectory(${NAVCORE_SOURCE_DIR} navcore)
else()
  find_package(navcore 0.1 REQUIRED)
endif()
add_executable(navcore_consumer main.cpp)
target_link_libraries(navcore_consumer PRIVATE navcore::navcore navcore::io navcore::box2d)
