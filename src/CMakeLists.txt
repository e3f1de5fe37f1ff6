# lakecast_io: NetCDF reader, GIS readers, demo data generator, scene file, app glue.
add_library(lakecast_io STATIC
    app_paths.cpp
    tf_setup.cpp
    io/cf_time.cpp
    io/netcdf_file.cpp
    io/cf_roles.cpp
    io/grid_columns.cpp
    io/crs.cpp
    io/horizontal_grid.cpp
    io/water_columns.cpp
    io/vertical_coord.cpp
    io/time_coord.cpp
    io/dataset.cpp
    io/unstructured_mesh.cpp
    io/unstructured_field.cpp
    io/synth.cpp
    io/gis.cpp
    io/lake_shell.cpp
    scene.cpp
    html_report.cpp
    scene_cli.cpp
    pipeline.cpp
    progress.cpp
    geotiff_out.cpp
    io/transect_input.cpp
    section_plot.cpp
)
target_include_directories(lakecast_io PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(lakecast_io PRIVATE
    LAKECAST_DATA_FROM_BIN="${LAKECAST_DATA_FROM_BIN}"
    LAKECAST_BUILD_TREE="${PROJECT_BINARY_DIR}"
    LAKECAST_BUILD_TREE_DATA_DIR="${LAKECAST_BUILD_TREE_DATA_DIR}")
target_link_libraries(lakecast_io
    PUBLIC  lakecast_render lakecast_geometry
    PRIVATE netCDF::netcdf GDAL::GDAL toml11::toml11 TBB::tbb CLI11::CLI11 lakecast_warnings)

# lakecast_movie: time-series movies (frame times, camera paths, ffmpeg encoder, frame folders).
add_subdirectory(movie)

# The executable: one .cpp per subcommand.
add_executable(lakecast
    main.cpp
    cmd_info.cpp
    cmd_synth.cpp
    cmd_shell.cpp
    cmd_histogram.cpp
    cmd_tf.cpp
    cmd_render.cpp
    cmd_demo.cpp
    cmd_bench.cpp
    cmd_movie.cpp
    render_section.cpp
)
target_link_libraries(lakecast PRIVATE lakecast_movie lakecast_io lakecast_render lakecast_geometry
    CLI11::CLI11 TBB::tbb lakecast_warnings)

# The image codec module is loaded at run time; build it with the binary
add_dependencies(lakecast lakecast_oiio)

install(TARGETS lakecast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
