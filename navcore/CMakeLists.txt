# navcore::navcore, the core library: geometry kernel, roadmaps, queries.
# Depends on Eigen (interop header) and Clipper (polygon union / offset) only.
file(GLOB NAVCORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(navcore ${NAVCORE_SOURCES})
add_library(navcore::navcore ALIAS navcore)
set_target_properties(navcore PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  POSITION_INDEPENDENT_CODE ON EXPORT_NAME navcore)
target_include_directories(navcore
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(navcore PUBLIC Eigen3::Eigen PRIVATE PkgConfig::NAVCORE_CLIPPER)
find_package(Threads REQUIRED)
target_link_libraries(navcore PRIVATE Threads::Threads)
navcore_target_warnings(navcore)
install(TARGETS navcore EXPORT navcoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/navcore DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(NAVCORE_BUILD_IO)
  add_subdirectory(io)
endif()
