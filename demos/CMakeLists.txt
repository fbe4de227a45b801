# The `navcore` command line (CONTRACT.md §4-6) and the demos.
if(NAVCORE_BUILD_IO)
  add_subdirectory(cli)
endif()
if(NAVCORE_BUILD_IO AND NAVCORE_BUILD_BOX2D)
  add_subdirectory(headless_sim)
endif()
