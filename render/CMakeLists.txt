# lakecast_render: volume sampling, histogram, palettes, transfer functions, camera,
# marchers (scalar reference + Highway SIMD), framebuffer, renderFrame, overlays, output.
add_library(lakecast_render STATIC
    # -- core / output
    framebuffer.cpp
    image_io.cpp
    volume_grid.cpp
    # -- transfer functions, palettes, charts, text (TF work)
    histogram.cpp
    palette.cpp
    palette_data.cpp
    transfer_function.cpp
    color_metrics.cpp
    text.cpp
    chart.cpp
    colour_bar.cpp
    overlay_layout.cpp
    # -- volume, camera, marchers, renderFrame (renderer work)
    volume.cpp
    camera.cpp
    grid_intervals.cpp
    marcher_scalar.cpp
    marcher_simd.cpp
    surface_shading.cpp
    render_frame.cpp
    # -- sections and slices
    section.cpp
)
add_library(lakecast::render ALIAS lakecast_render)
target_include_directories(lakecast_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_render
    PUBLIC  lakecast_geometry glm::glm
    PRIVATE OpenImageIO::OpenImageIO TBB::tbb hwy::hwy Freetype::Freetype Fontconfig::Fontconfig
            lakecast_warnings)
