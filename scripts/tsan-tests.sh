#!/usr/bin/env bash
# ThreadSanitizer run of tests/reliability/test_render_threads.cpp: renderFrame called
# from two std::threads at once, on a shared Volume, TF table and Embree ShellScene, each
# with its own FrameCache, must give the sequential images. Builds only the
# lakecast_thread_tests target (render and geometry libraries) with gcc -fsanitize=thread
# into build-tsan/ and runs it with halt_on_error=1.
#
# libtbb and libembree3 are not instrumented. TBB's hand-off of a parallel_for body to a
# worker is ordered by an atomic inside libtbb, which TSan cannot see, so with TBB workers
# every variable the body captures is reported as a race (measured: the first report is the
# closure's reference to a thread-local scratch in renderFrame). The test therefore runs TBB
# without workers under TSan (tbb::global_control in the test): the concurrency checked is
# that of the two std::threads, i.e. renderFrame itself being re-entrant. The tile loop
# inside renderFrame (TBB) is not covered by this run; scripts/tsan.supp keeps TBB's and
# Embree's own internals quiet. Not part of ctest or .ci/run (a second sanitizer build does
# not fit in CI's time limit next to the ASan one); run it after touching the threading.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build-tsan
if [ ! -f "$B/build.ninja" ]; then
  cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_C_FLAGS="-fsanitize=thread" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DLAKECAST_BUILD_BENCH=OFF
fi
cmake --build "$B" -j "$(nproc)" --target lakecast_thread_tests
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp}"
"$B/tests/lakecast_thread_tests" "${@}"
