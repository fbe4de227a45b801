cmake_minimum_required(VERSION 3.22)
project(navcore VERSION 0.1.0 DESCRIPTION "2D navigation middleware: exact visibility graphs and spanners over Box2D worlds" LANGUAGES CXX)

# Everything the project offers is behind a NAVCORE_* option; tests, demos and
# benchmarks are only on by default when navcore is the top-level project, so
# add_subdirectory(navcore) in a game builds just the libraries.
option(NAVCORE_BUILD_BOX2D "Build the Box2D 2.4 integration (navcore::box2d)" ON)
option(NAVCORE_BUILD_CAIRO "Build the cairo PNG debug-draw backend (navcore::draw_cairo) when cairo is installed" ON)
option(NAVCORE_BUILD_IO "Build the file formats library (navcore::io, nlohmann-json)" ON)
option(NAVCORE_BUILD_FCL "Build the FCL 0.7 clearance checks (navcore::fcl) when libfcl-dev is installed" ON)
option(NAVCORE_BUILD_DEMOS "Build the navcore command line and demos" ${PROJECT_IS_TOP_LEVEL})
option(NAVCORE_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(NAVCORE_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(NAVCORE_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(NAVCORE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI turns this on)" OFF)
option(NAVCORE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(cmake/NavcoreWarnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NAVCORE_CLIPPER REQUIRED IMPORTED_TARGET polyclipping)

add_subdirectory(navcore)
if(NAVCORE_BUILD_BOX2D)
  add_subdirectory(integration)
endif()
# navcore::fcl only where Debian's libfcl-dev (0.7) is found; NAVCORE_HAVE_FCL says which.
set(NAVCORE_HAVE_FCL OFF)
if(NAVCORE_BUILD_FCL)
  find_package(fcl 0.7 CONFIG QUIET)
  if(fcl_FOUND)
    set(NAVCORE_HAVE_FCL ON)
    add_subdirectory(integration/fcl)
  else()
    message(STATUS "navcore: FCL 0.7 not found (libfcl-dev), navcore::fcl is not built")
  endif()
endif()
if(NAVCORE_BUILD_CAIRO)
  add_subdirectory(integration/cairo)
endif()
if(NAVCORE_BUILD_DEMOS)
  add_subdirectory(demos)
endif()
if(NAVCORE_BUILD_TESTS OR NAVCORE_BUILD_BENCH OR NAVCORE_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()

# Package export: find_package(navcore) in another project gives
# navcore::navcore, navcore::io and navcore::box2d.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/navcoreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/navcoreConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/navcore)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/navcoreConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT navcoreTargets NAMESPACE navcore:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/navcore)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/navcoreConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/navcoreConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/navcore)
