# Tests: one GoogleTest binary per folder, every case registered with CTest.
# Data: the bundled assets/ and the shared Moving AI maps. The maps are read in
# place (never copied): NAVCORE_MOVINGAI_DIR at configure time, or the
# environment variable of the same name at run time, overrides the default.
set(NAVCORE_MOVINGAI_DIR "${PROJECT_SOURCE_DIR}/../shared/movingai" CACHE PATH "Moving AI maps and scenarios")

if(NAVCORE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)

  function(navcore_add_test_dir dir)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    if(NOT sources)
      return()
    endif()
    set(target navcore_${dir}_tests)
    add_executable(${target} ${sources})
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/navcore/src ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE
      NAVCORE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
      NAVCORE_MOVINGAI_DIR="${NAVCORE_MOVINGAI_DIR}")
    navcore_target_warnings(${target})
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endfunction()

  navcore_add_test_dir(unit navcore::navcore PkgConfig::NAVCORE_CLIPPER)  # Clipper: the union twins
  # Its own binary: it replaces the global operator new to count allocations.
  navcore_add_test_dir(alloc navcore::navcore)
  if(NAVCORE_BUILD_IO)
    navcore_add_test_dir(io navcore::io)
    find_package(nlohmann_json 3.10 REQUIRED)
    navcore_add_test_dir(scenario navcore::io nlohmann_json::nlohmann_json)
  endif()
  if(NAVCORE_BUILD_BOX2D)
    navcore_add_test_dir(box2d navcore::box2d)
  endif()
  if(NAVCORE_HAVE_FCL AND NAVCORE_BUILD_IO)
    navcore_add_test_dir(fcl navcore::fcl navcore::io)
  endif()
  if(TARGET navcore_draw_cairo)
    navcore_add_test_dir(draw navcore::draw_cairo)
  endif()
  if(TARGET navcore_game_loop)
    add_subdirectory(game_loop)
  endif()
  if(TARGET navcore_sim)
    navcore_add_test_dir(sim navcore_sim)  # the headless simulation on every bundled level
  endif()
  if(NAVCORE_BUILD_DEMOS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
    add_subdirectory(cli)
  endif()
endif()

if(NAVCORE_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(NAVCORE_BUILD_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
