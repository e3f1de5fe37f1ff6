# libFuzzer targets (clang only; built by scripts/fuzz.sh into build-fuzz/, not by the
# normal build or ctest). The libraries are compiled with -fsanitize=fuzzer-no-link plus
# ASan/UBSan by the script's CMAKE_CXX_FLAGS; only the targets link the fuzzer runtime.
foreach(_t scene palette shoreline netcdf)
  add_executable(fuzz_${_t} fuzz_${_t}.cpp)
  target_include_directories(fuzz_${_t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${_t} PRIVATE lakecast_io lakecast_render lakecast_geometry)
  target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
endforeach()
