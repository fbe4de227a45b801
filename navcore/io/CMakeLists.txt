# navcore::io: the outside contract's file formats (scene and script JSON,
# Moving AI .map/.scen). Kept out of the core so that the core has no JSON
# dependency.
find_package(nlohmann_json 3.10 REQUIRED)
file(GLOB NAVCORE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(navcore_io ${NAVCORE_IO_SOURCES})
add_library(navcore::io ALIAS navcore_io)
set_target_properties(navcore_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_include_directories(navcore_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(navcore_io PUBLIC navcore PRIVATE nlohmann_json::nlohmann_json)
navcore_target_warnings(navcore_io)
install(TARGETS navcore_io EXPORT navcoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/navcore DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
