# demos/game_loop: an interactive SDL2 window (Debian's libsdl2-dev) over a
# level, agents and the budgeted QueryService; also runs headless
# (SDL_VIDEODRIVER=dummy, --frames N, scripted input) for its CTest test
# (tests/game_loop). Built only where SDL2 is found.
find_package(SDL2 CONFIG QUIET)
if(NOT SDL2_FOUND)
  message(STATUS "navcore: SDL2 not found (libsdl2-dev), demos/game_loop is not built")
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)
add_executable(navcore_game_loop main.cpp sdl_draw.cpp bitmap_font.cpp)
set_target_properties(navcore_game_loop PROPERTIES OUTPUT_NAME game_loop)
target_link_libraries(navcore_game_loop PRIVATE navcore::io navcore::navcore CLI11::CLI11 SDL2::SDL2)
target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
if(TARGET navcore::fcl)
  # The agents' least clearance, measured by FCL (navcore::fcl).
  target_link_libraries(navcore_game_loop PRIVATE navcore::fcl)
  target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_FCL=1)
else()
  target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_FCL=0)
endif()
if(TARGET navcore::box2d)
  # R.U.B.E. levels (assets/levels) through the Box2D integration.
  target_link_libraries(navcore_game_loop PRIVATE navcore::box2d)
  target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_BOX2D=1)
else()
  target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_BOX2D=0)
endif()
# PNG screenshots through cairo where it is installed (BMP, SDL's own format, always).
pkg_check_modules(NAVCORE_GAME_LOOP_CAIRO QUIET IMPORTED_TARGET cairo)
if(NAVCORE_GAME_LOOP_CAIRO_FOUND)
  target_link_libraries(navcore_game_loop PRIVATE PkgConfig::NAVCORE_GAME_LOOP_CAIRO)
  target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_CAIRO=1)
else()
  target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_CAIRO=0)
endif()
navcore_target_warnings(navcore_game_loop)
