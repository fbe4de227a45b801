# demos/game_loop run headless (SDL's dummy video driver) for a fixed number
# of frames with scripted input: select every agent by a drag, send them
# across the level, switch the roadmap, send them back. check_game_loop.cmake
# asserts on its summary line: every agent arrived, no request failed, no
# tick did more search work than its budget, the agents' FCL clearance stayed
# at least their radius; and that the screenshot was written.
add_test(NAME game_loop.headless_rooms
  COMMAND ${CMAKE_COMMAND}
    -DGAME_LOOP=$<TARGET_FILE:navcore_game_loop>
    -DSCREENSHOT=${CMAKE_CURRENT_BINARY_DIR}/game_loop_rooms.bmp
    "-DARGS=--scene|${PROJECT_SOURCE_DIR}/assets/scenes/rooms.json|--agents|6|--radius|0.3|--frames|720|--budget-expansions|5|--drag|0,40,960,520@2|--right-click|800,400@5|--key|g@150|--right-click|100,200@300"
    -DAGENTS=6 -DRADIUS=0.3 -DBUDGET_EXPANSIONS=5
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_game_loop.cmake)
set_tests_properties(game_loop.headless_rooms PROPERTIES ENVIRONMENT "SDL_VIDEODRIVER=dummy;SDL_AUDIODRIVER=dummy" TIMEOUT 120)

add_test(NAME game_loop.bad_option_exits_2
  COMMAND ${CMAKE_COMMAND} -DGAME_LOOP=$<TARGET_FILE:navcore_game_loop> "-DARGS=--frames|1|--click|12@3" -DEXPECT_EXIT=2
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_game_loop.cmake)
set_tests_properties(game_loop.bad_option_exits_2 PROPERTIES ENVIRONMENT "SDL_VIDEODRIVER=dummy;SDL_AUDIODRIVER=dummy" TIMEOUT 60)
