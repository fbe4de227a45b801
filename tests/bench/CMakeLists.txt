# Benchmarks: every bench_*.cpp here is one executable linked with the core,
# the io library and Google Benchmark (they may use plain main() instead).
# bench_cgal_*.cpp are built only when CGAL (Debian's libcgal-dev, a benchmark
# baseline, never a library dependency) is found; bench_detour_*.cpp only when
# Recast/Detour (librecast-dev) is found.
find_package(benchmark REQUIRED)
find_package(CGAL QUIET)
find_path(NAVCORE_DETOUR_INCLUDE recastnavigation/DetourNavMesh.h)
find_library(NAVCORE_DETOUR_LIB Detour)
find_library(NAVCORE_RECAST_LIB Recast)
# The Moving AI driver shared with `navcore bench` (demos/movingai_bench),
# here too when the demos are not built.
if(NOT TARGET navcore_movingai_bench AND TARGET navcore_io)
  add_subdirectory(${PROJECT_SOURCE_DIR}/demos/movingai_bench ${CMAKE_CURRENT_BINARY_DIR}/movingai_bench)
endif()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^bench_cgal_" AND NOT CGAL_FOUND)
    message(STATUS "navcore: CGAL not found, skipping ${name}")
    continue()
  endif()
  if(name MATCHES "^bench_detour_" AND (NOT NAVCORE_DETOUR_INCLUDE OR NOT NAVCORE_DETOUR_LIB OR NOT NAVCORE_RECAST_LIB
                                         OR NOT TARGET navcore_movingai_bench))
    message(STATUS "navcore: Recast/Detour or navcore::io not found, skipping ${name}")
    continue()
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/navcore/src ${PROJECT_SOURCE_DIR}/demos/movingai_bench)
  target_link_libraries(${name} PRIVATE navcore::navcore benchmark::benchmark)
  if(TARGET navcore_io)
    target_link_libraries(${name} PRIVATE navcore::io)
  endif()
  if(name MATCHES "^bench_cgal_")
    target_link_libraries(${name} PRIVATE CGAL::CGAL)
  endif()
  if(name MATCHES "^bench_detour_")
    target_include_directories(${name} PRIVATE ${NAVCORE_DETOUR_INCLUDE})
    target_link_libraries(${name} PRIVATE navcore_movingai_bench ${NAVCORE_DETOUR_LIB} ${NAVCORE_RECAST_LIB})
  endif()
  target_compile_definitions(${name} PRIVATE NAVCORE_MOVINGAI_DIR="${NAVCORE_MOVINGAI_DIR}" NAVCORE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  navcore_target_warnings(${name})
endforeach()
