# demos/game_loop run headless (SDL's dummy video driver) for a fixed number
# of frames with scripted input: select every agent by a drag, send them
# across the level, switch the roadmap (G) on the way, send them back.
# check_game_loop.cmake asserts on its summary line: every agent arrived, no
# request failed, the largest tick did exactly the expansion budget (the
# searches were sliced, never over budget), the roadmap switch happened where
# the build has a second roadmap, the agents' FCL clearance stayed at least
# their radius; and that the screenshot was written.
function(navcore_game_loop_test name agents budget)
  list(JOIN ARGN "|" args)
  add_test(NAME game_loop.${name}
    COMMAND ${CMAKE_COMMAND}
      -DGAME_LOOP=$<TARGET_FILE:navcore_game_loop>
      -DSCREENSHOT=${CMAKE_CURRENT_BINARY_DIR}/game_loop_${name}.bmp
      "-DARGS=--agents|${agents}|--radius|0.3|--budget-expansions|${budget}|${args}"
      -DAGENTS=${agents} -DRADIUS=0.3 -DBUDGET_EXPANSIONS=${budget} -DEXPECT_SWITCH=ON
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_game_loop.cmake)
  set_tests_properties(game_loop.${name} PROPERTIES ENVIRONMENT "SDL_VIDEODRIVER=dummy;SDL_AUDIODRIVER=dummy" TIMEOUT 300)
endfunction()

navcore_game_loop_test(scene_rooms 6 5
  --scene ${PROJECT_SOURCE_DIR}/assets/scenes/rooms.json --frames 720
  --drag 0,40,960,520@2 --right-click 800,400@5 --key g@150 --right-click 100,200@300)
if(TARGET navcore::box2d)
  # The R.U.B.E. maze (assets/levels, loaded through navcore::box2d).
  navcore_game_loop_test(rube_maze 4 20
    --level ${PROJECT_SOURCE_DIR}/assets/levels/maze.json --frames 1300
    --drag 0,40,960,520@2 --right-click 780,480@5 --key g@200)
endif()

add_test(NAME game_loop.bad_option_exits_2
  COMMAND ${CMAKE_COMMAND} -DGAME_LOOP=$<TARGET_FILE:navcore_game_loop> "-DARGS=--frames|1|--click|12@3" -DEXPECT_EXIT=2
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_game_loop.cmake)
add_test(NAME game_loop.missing_level_exits_2
  COMMAND ${CMAKE_COMMAND} -DGAME_LOOP=$<TARGET_FILE:navcore_game_loop>
    "-DARGS=--frames|1|--scene|${CMAKE_CURRENT_BINARY_DIR}/no_such_level.json" -DEXPECT_EXIT=2
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_game_loop.cmake)
set_tests_properties(game_loop.bad_option_exits_2 game_loop.missing_level_exits_2
  PROPERTIES ENVIRONMENT "SDL_VIDEODRIVER=dummy;SDL_AUDIODRIVER=dummy" TIMEOUT 60)
