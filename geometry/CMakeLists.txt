# lakecast_geometry: shoreline, bathymetry, the CGAL shell builder (one TU), Embree scene.

# CGAL lives in this one translation unit. It is an OBJECT library so that CGAL's
# compile flags (-frounding-math, its include paths) stay off every other file, while
# its link requirements (gmp, mpfr) still reach lakecast_geometry's consumers.
add_library(lakecast_geometry_cgal OBJECT
    shell_builder.cpp
)
target_include_directories(lakecast_geometry_cgal PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_geometry_cgal PRIVATE CGAL::CGAL glm::glm lakecast_warnings)
set_target_properties(lakecast_geometry_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(lakecast_geometry STATIC
    atomic_file.cpp
    shoreline.cpp
    mask_outline.cpp
    bathymetry.cpp
    shell_mesh.cpp
    ray_intervals.cpp
    embree_device.cpp
    shell_scene.cpp
)
add_library(lakecast::geometry ALIAS lakecast_geometry)
target_include_directories(lakecast_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_geometry
    PUBLIC  glm::glm
    PRIVATE lakecast_geometry_cgal embree TBB::tbb lakecast_warnings)
