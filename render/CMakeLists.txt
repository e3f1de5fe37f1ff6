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
    bed_occlusion.cpp
    drape.cpp
    render_frame.cpp
    # -- sections and slices
    section.cpp
    section_surfaces.cpp
    contours.cpp
    water_surface.cpp
    exploded.cpp
)
add_library(lakecast::render ALIAS lakecast_render)
target_include_directories(lakecast_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_render
    PUBLIC  lakecast_geometry glm::glm
    PRIVATE PNG::PNG TBB::tbb "$<$<NOT:$<BOOL:$<TARGET_PROPERTY:LAKECAST_LAZY_LINK>>>:hwy::hwy>"
            Freetype::Freetype Fontconfig::Fontconfig ${CMAKE_DL_LIBS}
            lakecast_warnings)
# Where image_io.cpp looks for the OIIO codec module (see render/detail/image_codec.h)
target_compile_definitions(lakecast_render PRIVATE
    LAKECAST_MODULES_FROM_BIN="${LAKECAST_MODULES_FROM_BIN}"
    LAKECAST_BUILD_TREE="${PROJECT_BINARY_DIR}"
    LAKECAST_BUILD_TREE_MODULE_DIR="${LAKECAST_BUILD_TREE_MODULE_DIR}")

# The OpenImageIO codec, a dlopen'ed module: OIIO's ~250 shared libraries load only when
# an EXR/TIFF is written or an image is read, not at every start of lakecast.
add_library(lakecast_oiio MODULE image_codec_oiio.cpp)
target_include_directories(lakecast_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lakecast_oiio PRIVATE OpenImageIO::OpenImageIO lakecast_warnings)
set_target_properties(lakecast_oiio PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY "${LAKECAST_BUILD_TREE_MODULE_DIR}"
    CXX_VISIBILITY_PRESET hidden)
install(TARGETS lakecast_oiio LIBRARY DESTINATION ${LAKECAST_INSTALL_MODULEDIR})
