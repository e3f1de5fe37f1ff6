# lakecast_bench: Google Benchmark micro-benchmarks (sampler, marcher, intervals).
# Sources are added as the kernels land.
set(LAKECAST_BENCH_SOURCES
    bench_marcher.cpp
    bench_intervals.cpp
)
if(LAKECAST_BENCH_SOURCES)
  add_executable(lakecast_bench ${LAKECAST_BENCH_SOURCES})
  target_link_libraries(lakecast_bench PRIVATE lakecast_io lakecast_render lakecast_geometry
      benchmark::benchmark benchmark::benchmark_main lakecast_warnings)
  target_compile_definitions(lakecast_bench PRIVATE LAKECAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
