# navcore_movingai_bench: the Moving AI benchmark driver shared by `navcore
# bench` (demos/cli) and tests/bench/bench_detour_movingai (which adds the
# Recast/Detour rows). It times the join and the search of a query apart with
# the internal detail::SlicedSearch, so it sees navcore/src; the library
# itself never depends on it.
add_library(navcore_movingai_bench STATIC movingai_bench.cpp)
target_include_directories(navcore_movingai_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/navcore/src)
target_link_libraries(navcore_movingai_bench PUBLIC navcore::navcore navcore::io)
navcore_target_warnings(navcore_movingai_bench)
