# navcore_pictures: PNG pictures of the subdivisions (Delaunay, Voronoi,
# Gabriel, RNG, CDT, clearance roadmap) through the cairo debug draw; the
# ones in docs/images/ come from it (docs/delaunay.md has the command).
add_executable(navcore_pictures main.cpp)
target_link_libraries(navcore_pictures PRIVATE navcore::draw_cairo navcore::io navcore::navcore)
navcore_target_warnings(navcore_pictures)
