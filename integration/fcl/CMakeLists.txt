# navcore::fcl: path clearance measured by FCL 0.7 (Debian's libfcl-dev), an
# independent check of navcore's paths. FCL never reaches the core. Its CMake
# target `fcl` is used, not pkg-config: `pkg-config --cflags fcl` adds
# -std=c++11, which would silently downgrade the language (ECOSYSTEM.md §0).
file(GLOB NAVCORE_FCL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(navcore_fcl ${NAVCORE_FCL_SOURCES})
add_library(navcore::fcl ALIAS navcore_fcl)
set_target_properties(navcore_fcl PROPERTIES EXPORT_NAME fcl POSITION_INDEPENDENT_CODE ON)
target_include_directories(navcore_fcl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(navcore_fcl PUBLIC navcore PRIVATE fcl)
navcore_target_warnings(navcore_fcl)
install(TARGETS navcore_fcl EXPORT navcoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/navcore DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
