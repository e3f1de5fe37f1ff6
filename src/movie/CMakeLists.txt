# lakecast_movie: what `lakecast movie` needs beyond the still pipeline.
add_library(lakecast_movie STATIC
    time_interp.cpp
    camera_path.cpp
    movie_settings.cpp
    encoder.cpp
    frame_store.cpp
    progress.cpp
    movie_renderer.cpp
)
target_include_directories(lakecast_movie PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_movie
    PUBLIC  lakecast_io lakecast_render lakecast_geometry
    PRIVATE toml11::toml11 lakecast_warnings)
