# lakecast_tests: one Catch2 binary; one file per module, mirroring the folders.
add_executable(lakecast_tests
    # -- core
    render/test_image_io.cpp
    test_scene.cpp
    test_scene_cli.cpp
    test_progress.cpp
    # -- io (dataset reader, synth, info)
    io/test_cf_time.cpp
    io/test_dataset.cpp
    io/test_synth.cpp
    io/test_cli_io.cpp
    io/test_roms.cpp
    io/test_si3d.cpp
    io/test_conventions.cpp
    io/test_gis.cpp
    io/test_bad_files.cpp
    io/test_crs.cpp
    io/test_shoreline_cache.cpp
    io/test_unstructured.cpp
    # -- geometry (shoreline, shell, intervals, Embree)
    geometry/test_shoreline.cpp
    geometry/test_shell_builder.cpp
    geometry/test_ray_intervals.cpp
    geometry/test_shell_scene.cpp
    geometry/test_lake_shell.cpp
    geometry/test_shell_cache.cpp
    geometry/test_sha256.cpp
    geometry/test_shoreline_choice.cpp
    geometry/test_shore_artefacts.cpp
    # -- transfer functions
    render/test_histogram.cpp
    render/test_value_table.cpp
    render/test_palette.cpp
    render/test_tf.cpp
    render/test_tf_json.cpp
    render/test_tf_extensions.cpp
    render/test_text.cpp
    render/test_colour_bar.cpp
    render/test_tf_cli.cpp
    render/test_vector_figures.cpp
    # -- renderer
    render/test_volume.cpp
    render/test_camera.cpp
    render/test_overlay_layout.cpp
    render/test_marcher.cpp
    render/test_render_frame.cpp
    render/test_bed_shading.cpp
    render/test_bed_occlusion.cpp
    render/test_simd.cpp
    render/test_section.cpp
    render/test_section_surfaces.cpp
    render/test_drape.cpp
    pipeline/test_section_cli.cpp
    pipeline/test_framing.cpp
    pipeline/test_figures.cpp
    # -- the pipeline (dataset -> shell -> render -> image), in-process and through the CLI
    pipeline/test_pipeline.cpp
    pipeline/test_reproducible.cpp
    pipeline/test_geotiff.cpp
    pipeline/test_map2d.cpp
    # -- reliability (output writer, bad-input corpus)
    reliability/test_atomic_file.cpp
    reliability/test_bad_inputs.cpp
    reliability/test_netcdf_header.cpp
    reliability/test_render_threads.cpp
    # -- movies
    movie/test_movie_units.cpp
    movie/test_movie_cli.cpp
)
target_link_libraries(lakecast_tests PRIVATE lakecast_movie lakecast_io lakecast_render lakecast_geometry
    Catch2::Catch2WithMain netCDF::netcdf GDAL::GDAL OpenImageIO::OpenImageIO lakecast_warnings)
target_compile_definitions(lakecast_tests PRIVATE
    LAKECAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LAKECAST_BINARY_PATH="$<TARGET_FILE:lakecast>")
add_dependencies(lakecast_tests lakecast lakecast_oiio)
# Tests tagged [realdata] read real files from others; when those are absent they print
# the skip marker (tests/support/realdata.h) and ctest reports them as skipped.
# The shell cache of the tests lives in the build folder, not in the user's ~/.cache
catch_discover_tests(lakecast_tests TEST_SPEC "~[realdata]"
    PROPERTIES ENVIRONMENT "LAKECAST_CACHE_DIR=${PROJECT_BINARY_DIR}/test_shell_cache")
catch_discover_tests(lakecast_tests TEST_SPEC "[realdata]"
    PROPERTIES SKIP_REGULAR_EXPRESSION "lakecast-test-skipped:" LABELS realdata
               ENVIRONMENT "LAKECAST_CACHE_DIR=${PROJECT_BINARY_DIR}/test_shell_cache")

# Architecture check: public headers must not include third-party APIs (docs/method.md §1).
add_test(NAME architecture_public_headers
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_headers.cmake)

# Install and package: the installed tree runs on its own and can be moved; the .deb's
# Depends match what the binary links.
add_test(NAME install_relocatable
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DVERSION=${PROJECT_VERSION}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_relocatable.cmake)
list(JOIN LAKECAST_DEB_DEPENDS "," _deb_depends)
list(JOIN LAKECAST_LAZY_LIBRARY_FILES "," _lazy_files)
add_test(NAME debian_package
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DEXE=$<TARGET_FILE:lakecast>
            -DMODULES=$<TARGET_FILE:lakecast_oiio> -DMODULE_DIR=${LAKECAST_INSTALL_MODULEDIR}
            -DVERSION=${PROJECT_VERSION} -DDEPENDS=${_deb_depends} -DLAZY=${_lazy_files}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install/debian_package.cmake)
set_tests_properties(debian_package PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
if(LAKECAST_LAZY_LIBRARY_FILES)
  add_test(NAME lazy_libs
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/lazy_libs.sh $<TARGET_FILE:lakecast>
              ${PROJECT_SOURCE_DIR}/data/demo/chaohu_chla.nc)
endif()

# The render / thread tests alone, for the ThreadSanitizer run (scripts/tsan-tests.sh): a
# TSan build then compiles only the render and geometry libraries. Not built by default
# and not registered with ctest (lakecast_tests holds the same tests).
add_executable(lakecast_thread_tests EXCLUDE_FROM_ALL
    reliability/test_render_threads.cpp)
target_link_libraries(lakecast_thread_tests PRIVATE lakecast_render lakecast_geometry
    Catch2::Catch2WithMain OpenImageIO::OpenImageIO TBB::tbb lakecast_warnings)
target_compile_definitions(lakecast_thread_tests PRIVATE
    LAKECAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The demo's report in a real browser: every image and the movie load in headless Chromium
# (skipped where Debian's chromium is not installed; scripts/install-deps.sh installs it, so
# CI runs it). The script bounds each browser run to 300 s; ctest stops the whole at 900 s.
add_test(NAME report_in_browser
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/check_report.sh $<TARGET_FILE:lakecast>
            ${PROJECT_SOURCE_DIR})
set_tests_properties(report_in_browser PROPERTIES SKIP_RETURN_CODE 77 LABELS browser TIMEOUT 900
    ENVIRONMENT "LAKECAST_CACHE_DIR=${PROJECT_BINARY_DIR}/test_shell_cache")
