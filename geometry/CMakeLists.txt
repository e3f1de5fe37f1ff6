# lakecast_geometry: shoreline, bathymetry, the CGAL shell builder (one TU), Embree scene.

# CGAL lives in this one translation unit. It is an OBJECT library so that CGAL's
# compile flags (-frounding-math, its include paths) stay off every other file, while
# its link requirements (gmp, mpfr) still reach lakecast_geometry's consumers.
# The shell cache's key holds a hash of the code that builds a shell (shell_cache.h).
set(_shell_sources
    ${CMAKE_CURRENT_SOURCE_DIR}/shell_builder.cpp ${CMAKE_CURRENT_SOURCE_DIR}/shell_builder.h
    ${CMAKE_CURRENT_SOURCE_DIR}/shell_mesh.h ${CMAKE_CURRENT_SOURCE_DIR}/bathymetry.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/shoreline.cpp)
set(_shell_hash_header ${PROJECT_BINARY_DIR}/generated/geometry/shell_builder_source.h)
list(JOIN _shell_sources "|" _shell_sources_arg)
add_custom_command(OUTPUT ${_shell_hash_header}
    COMMAND ${CMAKE_COMMAND} "-DSOURCES=${_shell_sources_arg}" -DOUT=${_shell_hash_header}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/source_hash.cmake
    DEPENDS ${_shell_sources} ${CMAKE_CURRENT_SOURCE_DIR}/source_hash.cmake
    COMMENT "shell builder source hash (shell cache key)" VERBATIM)
add_library(lakecast_geometry_cgal OBJECT
    shell_builder.cpp
    ${_shell_hash_header}
)
target_include_directories(lakecast_geometry_cgal PRIVATE ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR}/generated)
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
    triangle_grid.cpp
    shell_cache.cpp
    sha256.cpp
)
add_library(lakecast::geometry ALIAS lakecast_geometry)
# The grid's triangle loop is branch-free; GCC vectorises it only when comparisons may not
# trap (the results are the same: no exception flags are read anywhere).
set_source_files_properties(triangle_grid.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
target_include_directories(lakecast_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_geometry
    PUBLIC  glm::glm
    PRIVATE lakecast_geometry_cgal embree TBB::tbb lakecast_warnings)
