# The shoreline cache's key (src/io/gis.cpp) holds a hash of the code that reads and
# reprojects a shoreline, as the shell cache's holds the builder's.
set(_reader_sources ${CMAKE_CURRENT_SOURCE_DIR}/io/gis.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/gis.h
    ${PROJECT_SOURCE_DIR}/geometry/shoreline.cpp)
set(_reader_hash_header ${PROJECT_BINARY_DIR}/generated/src/io/shoreline_reader_source.h)
list(JOIN _reader_sources "|" _reader_sources_arg)
add_custom_command(OUTPUT ${_reader_hash_header}
    COMMAND ${CMAKE_COMMAND} "-DSOURCES=${_reader_sources_arg}" -DOUT=${_reader_hash_header}
            -DMACRO=LAKECAST_SHORELINE_READER_SOURCE_SHA
            -P ${PROJECT_SOURCE_DIR}/geometry/source_hash.cmake
    DEPENDS ${_reader_sources} ${PROJECT_SOURCE_DIR}/geometry/source_hash.cmake
    COMMENT "shoreline reader source hash (shoreline cache key)" VERBATIM)
# lakecast_io: NetCDF reader, GIS readers, demo data generator, scene file, app glue.
add_library(lakecast_io STATIC
    ${_reader_hash_header}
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
    io/shoreline_cache.cpp
    io/lake_shell.cpp
    scene.cpp
    html_report.cpp
    scene_cli.cpp
    pipeline.cpp
    progress.cpp
    geotiff_out.cpp
    figures_cairo.cpp
    io/transect_input.cpp
    section_plot.cpp
)
target_include_directories(lakecast_io PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(lakecast_io PRIVATE
    LAKECAST_DATA_FROM_BIN="${LAKECAST_DATA_FROM_BIN}"
    LAKECAST_BUILD_TREE="${PROJECT_BINARY_DIR}"
    LAKECAST_BUILD_TREE_DATA_DIR="${LAKECAST_BUILD_TREE_DATA_DIR}")
# netCDF, GDAL and Cairo: linked as usual into every consumer (tests, fuzz targets, benches)
# except one with the property LAKECAST_LAZY_LINK (the lakecast executable), which links
# stubs that load them on first use instead (see below).
set(_lazy_off "$<NOT:$<BOOL:$<TARGET_PROPERTY:LAKECAST_LAZY_LINK>>>")
target_link_libraries(lakecast_io
    PUBLIC  lakecast_render lakecast_geometry
    PRIVATE "$<${_lazy_off}:netCDF::netcdf>" "$<${_lazy_off}:GDAL::GDAL>"
            "$<${_lazy_off}:PkgConfig::CAIRO>"
            toml11::toml11 TBB::tbb CLI11::CLI11 lakecast_warnings)

# lakecast_movie: time-series movies (frame times, camera paths, ffmpeg encoder, frame folders).
add_subdirectory(movie)

# The subcommands, one .cpp each (a library so that the lazy stubs below see what they call).
add_library(lakecast_cmds STATIC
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
target_link_libraries(lakecast_cmds PUBLIC lakecast_movie lakecast_io lakecast_render
    lakecast_geometry PRIVATE CLI11::CLI11 TBB::tbb lakecast_warnings)

add_executable(lakecast main.cpp)
target_link_libraries(lakecast PRIVATE lakecast_cmds CLI11::CLI11 TBB::tbb lakecast_warnings)

# Lazy loading of netCDF, GDAL, Cairo and Highway (x86-64 Linux): with their ~110
# dependencies the dynamic loader spent most of a `lakecast --version` mapping and
# relocating them. The
# executable links generated stubs instead (src/lazy/lazy_stubs.sh: one per function the
# libraries below call), and the first call loads the library (src/lazy/lazy_load.cpp).
# Elsewhere, or with -DLAKECAST_LAZY_LIBS=OFF, the executable links them as usual.
option(LAKECAST_LAZY_LIBS "load netCDF, GDAL, Cairo and Highway on first use (x86-64 Linux)" ON)
set(LAKECAST_LAZY_SONAMES "" CACHE INTERNAL "")
set(LAKECAST_LAZY_LIBRARY_FILES "" CACHE INTERNAL "")
# Not under sanitizers: their instrumentation refers to the libraries' data symbols (e.g.
# UBSan's vptr check to `typeinfo for OGRSpatialReference`), which the stubs do not provide.
if(LAKECAST_LAZY_LIBS AND CMAKE_SYSTEM_NAME STREQUAL "Linux"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"
   AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  enable_language(ASM)
  find_library(LAKECAST_LIB_NETCDF NAMES netcdf REQUIRED)
  find_library(LAKECAST_LIB_GDAL NAMES gdal REQUIRED)
  find_library(LAKECAST_LIB_CAIRO NAMES cairo HINTS ${CAIRO_LIBRARY_DIRS} REQUIRED)
  # Highway: its initialiser measures the timer (hwy::platform::TimerResolution), a few ms of
  # every start; only the SIMD marcher's dispatch needs the library.
  find_library(LAKECAST_LIB_HWY NAMES hwy REQUIRED)
  set(_stubs "")
  foreach(_name netcdf gdal cairo hwy)
    string(TOUPPER ${_name} _upper)
    set(_out ${CMAKE_CURRENT_BINARY_DIR}/lazy_${_name}.S)
    add_custom_command(OUTPUT ${_out}
        COMMAND ${CMAKE_COMMAND} -E env NM=${CMAKE_NM} READELF=${CMAKE_READELF}
                ${CMAKE_CURRENT_SOURCE_DIR}/lazy/lazy_stubs.sh ${_out} ${_name}
                ${LAKECAST_LIB_${_upper}} $<TARGET_FILE:lakecast_cmds>
                $<TARGET_FILE:lakecast_movie> $<TARGET_FILE:lakecast_io>
                $<TARGET_FILE:lakecast_render> $<TARGET_FILE:lakecast_geometry>
        DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lazy/lazy_stubs.sh lakecast_cmds lakecast_movie
                lakecast_io lakecast_render lakecast_geometry
        COMMENT "Lazy-loading stubs for ${_name}"
        VERBATIM)
    list(APPEND _stubs ${_out})
    file(REAL_PATH ${LAKECAST_LIB_${_upper}} _real)
    list(APPEND LAKECAST_LAZY_LIBRARY_FILES ${_real})
  endforeach()
  set(LAKECAST_LAZY_LIBRARY_FILES "${LAKECAST_LAZY_LIBRARY_FILES}" CACHE INTERNAL "")
  # Objects of the executable itself (an archive could be scanned before its callers).
  target_sources(lakecast PRIVATE lazy/lazy_load.cpp ${_stubs})
  set_target_properties(lakecast PROPERTIES LAKECAST_LAZY_LINK ON)
  target_link_libraries(lakecast PRIVATE ${CMAKE_DL_LIBS})
endif()

# The image codec module is loaded at run time; build it with the binary
add_dependencies(lakecast lakecast_oiio)

install(TARGETS lakecast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
