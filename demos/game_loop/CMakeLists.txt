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
# Optional parts: link `target` when it exists and tell the code through
# NAVCORE_GAME_LOOP_HAVE_<flag> (1 or 0).
function(game_loop_optional target flag)
  if(TARGET ${target})
    target_link_libraries(navcore_game_loop PRIVATE ${target})
    target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_${flag}=1)
  else()
    target_compile_definitions(navcore_game_loop PRIVATE NAVCORE_GAME_LOOP_HAVE_${flag}=0)
  endif()
endfunction()
game_loop_optional(navcore::fcl FCL)      # the agents' least clearance, measured by FCL
game_loop_optional(navcore::box2d BOX2D)  # R.U.B.E. levels (assets/levels)
# PNG screenshots through cairo where it is installed (BMP, SDL's own format, always).
pkg_check_modules(NAVCORE_GAME_LOOP_CAIRO QUIET IMPORTED_TARGET cairo)
game_loop_optional(PkgConfig::NAVCORE_GAME_LOOP_CAIRO CAIRO)
navcore_target_warnings(navcore_game_loop)
