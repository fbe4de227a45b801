# demos/headless_sim: agents on a Box2D world built from a bundled R.U.B.E.
# level, driven along paths from the budgeted QueryService; pictures through
# navcore::draw_cairo (SVG when cairo is missing). The simulation is a small
# library so that the scenario test (tests/sim) runs the same code.
add_library(navcore_sim STATIC sim.cpp pictures.cpp gif.cpp)
target_include_directories(navcore_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(navcore_sim PUBLIC navcore::box2d)
if(TARGET navcore_draw_cairo)
  target_link_libraries(navcore_sim PUBLIC navcore::draw_cairo)
  target_compile_definitions(navcore_sim PUBLIC NAVCORE_SIM_HAS_CAIRO=1)
endif()
if(TARGET navcore_fcl)
  target_link_libraries(navcore_sim PUBLIC navcore::fcl)
  target_compile_definitions(navcore_sim PUBLIC NAVCORE_SIM_HAS_FCL=1)
endif()
navcore_target_warnings(navcore_sim)

find_package(CLI11 CONFIG REQUIRED)
add_executable(headless_sim main.cpp)
target_link_libraries(headless_sim PRIVATE navcore_sim CLI11::CLI11)
target_compile_definitions(headless_sim PRIVATE NAVCORE_SIM_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
navcore_target_warnings(headless_sim)

add_executable(movingai_to_rube movingai_to_rube.cpp)
target_link_libraries(movingai_to_rube PRIVATE navcore::io)
navcore_target_warnings(movingai_to_rube)
