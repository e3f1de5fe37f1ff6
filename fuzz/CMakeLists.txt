# libFuzzer targets (clang only; built by scripts/fuzz.sh into build-fuzz/, not by the
# normal build or ctest). Each target links only the sources its parser needs (so the
# Highway marcher and the CGAL builder are not compiled under the fuzzer's sanitizers).
# Everything here is compiled with -fsanitize=fuzzer-no-link plus ASan/UBSan by the
# script's CMAKE_CXX_FLAGS; only the targets link the fuzzer runtime.
set(_root ${PROJECT_SOURCE_DIR})
set(_palette_src ${_root}/render/palette.cpp ${_root}/render/palette_data.cpp)
set(_shoreline_src ${_root}/src/io/gis.cpp ${_root}/geometry/shoreline.cpp
    ${_root}/geometry/bathymetry.cpp)
set(_netcdf_src ${_root}/src/io/dataset.cpp ${_root}/src/io/cf_roles.cpp
    ${_root}/src/io/cf_time.cpp ${_root}/src/io/grid_columns.cpp
    ${_root}/src/io/horizontal_grid.cpp ${_root}/src/io/netcdf_file.cpp
    ${_root}/src/io/time_coord.cpp ${_root}/src/io/vertical_coord.cpp
    ${_root}/src/io/water_columns.cpp ${_root}/src/io/crs.cpp ${_root}/render/volume_grid.cpp
    ${_root}/src/io/unstructured_mesh.cpp ${_root}/src/io/unstructured_field.cpp
    ${_root}/geometry/shoreline.cpp
    # the CRS facts cache (src/io/crs.cpp) keeps its entries beside the shell cache
    ${_root}/geometry/shell_cache.cpp ${_root}/geometry/sha256.cpp
    ${_root}/geometry/atomic_file.cpp ${_root}/fuzz/no_shell_builder.cpp)
# A scene's validation resolves palettes, ranges, named views and time labels of the data.
set(_scene_src ${_root}/src/scene.cpp ${_root}/render/camera.cpp ${_root}/render/histogram.cpp
    ${_palette_src} ${_netcdf_src})
foreach(_t scene palette shoreline netcdf)
  add_executable(fuzz_${_t} fuzz_${_t}.cpp ${_${_t}_src})
  target_include_directories(fuzz_${_t} PRIVATE ${_root} ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(fuzz_${_t} PRIVATE glm::glm)
  target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scene PRIVATE toml11::toml11 netCDF::netcdf GDAL::GDAL TBB::tbb)
target_link_libraries(fuzz_shoreline PRIVATE GDAL::GDAL)
target_link_libraries(fuzz_netcdf PRIVATE netCDF::netcdf GDAL::GDAL TBB::tbb)
