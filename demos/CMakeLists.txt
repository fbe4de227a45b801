# The `navcore` command line (CONTRACT.md §4-6) and the demos.
if(NAVCORE_BUILD_IO)
  add_subdirectory(cli)
endif()
if(NAVCORE_BUILD_IO)
  add_subdirectory(game_loop)
endif()
