# The `navcore` command line (CONTRACT.md §4): scene files and Moving AI
# benchmarks in, one JSON line per query out.
find_package(CLI11 CONFIG REQUIRED)
add_executable(navcore_cli main.cpp)
set_target_properties(navcore_cli PROPERTIES OUTPUT_NAME navcore)
target_link_libraries(navcore_cli PRIVATE navcore::io navcore::navcore navcore_movingai_bench CLI11::CLI11)
navcore_target_warnings(navcore_cli)
install(TARGETS navcore_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
