# navcore::draw_cairo: the PNG debug-draw backend (navcore/draw_cairo.h) over
# cairo (Debian libcairo2-dev). Optional: skipped with a note when cairo is
# missing, and then nothing that needs it is built (demos fall back to SVG).
pkg_check_modules(NAVCORE_CAIRO cairo)
if(NOT NAVCORE_CAIRO_FOUND)
  message(STATUS "navcore: cairo not found (libcairo2-dev); navcore::draw_cairo is not built")
  return()
endif()
add_library(navcore_draw_cairo src/draw_cairo.cpp)
add_library(navcore::draw_cairo ALIAS navcore_draw_cairo)
set_target_properties(navcore_draw_cairo PROPERTIES EXPORT_NAME draw_cairo POSITION_INDEPENDENT_CODE ON)
target_include_directories(navcore_draw_cairo
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${NAVCORE_CAIRO_INCLUDE_DIRS})
# The library's absolute path (not an imported target), so that the exported
# target needs nothing from a consumer's CMake.
target_link_libraries(navcore_draw_cairo PUBLIC navcore PRIVATE ${NAVCORE_CAIRO_LINK_LIBRARIES})
navcore_target_warnings(navcore_draw_cairo)
install(TARGETS navcore_draw_cairo EXPORT navcoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/navcore DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
