# lakecast_geometry: shoreline, bathymetry, the CGAL shell builder (one TU), Embree scene.
add_library(lakecast_geometry STATIC
    ray_intervals.cpp
)
add_library(lakecast::geometry ALIAS lakecast_geometry)
target_include_directories(lakecast_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_geometry
    PUBLIC  glm::glm
    PRIVATE embree TBB::tbb lakecast_warnings)
